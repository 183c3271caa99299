#pragma once
// The sections of report.html, one concept per file (section_*.cpp), each from the typed run
// folder. html_report.cpp puts them in order with the figures.
#include <string>

#include "calibration/result.hpp"
#include "report/run_view.hpp"
#include "runfolder/combine_file.hpp"
#include "runfolder/earth_field_file.hpp"
#include "runfolder/self_test_file.hpp"

namespace helmcal::report::html {

// The banner first on the page: calibration::judge_run's verdict and the key figures.
std::string verdict_section(const RunView& view);

// The fit: errors before and after against the paper's, the constants against Table I, the
// solver and data, the heading errors, and the correlation of the constants.
std::string metrics_table(const calibration::CalibrationReport& c);
std::string constants_table(const calibration::CalibrationReport& c);
std::string correlation_table(const calibration::CalibrationReport& c);
// Scalar, vector and ellipsoid side by side, in-sample and held out; empty when only the scalar
// fit ran (calibration.json without vector and ellipsoid).
std::string methods_section(const calibration::CalibrationReport& c);

std::string earth_field_section(const runfolder::EarthFieldFile& e);
std::string combine_section(const runfolder::CombineFile& c);
std::string self_test_section(const runfolder::SelfTestFile& s);
// playback.csv and playback.json: the figures over every update and the calibration check.
std::string playback_section(const PlaybackView& v);
// hil.csv and hil.json: the session's figures (docs/hil.md).
std::string hil_section(const HilView& v);
// sensors.json and sensors/NAME/: each sensor of a campaign of several, its fit and its place.
std::string sensors_section(const RunView& view);
// alignment.json: each pair's rotation, its sigma and the residual between their corrected fields.
std::string alignment_section(const runfolder::AlignmentFile& alignment);
// run.json, and which helmcal wrote the report.
std::string run_section(const RunView& view);

}  // namespace helmcal::report::html
