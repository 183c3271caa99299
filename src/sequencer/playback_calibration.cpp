#include "sequencer/playback_calibration.hpp"

#include <fmt/format.h>

#include <cmath>

#include "common/error.hpp"
#include "runfolder/calibration_file.hpp"

namespace helmcal::sequencer {

namespace {

std::string reasons_text(const calibration::Verdict& v) {
  std::string out;
  for (const std::string& r : v.reasons) out += (out.empty() ? "" : "; ") + r;
  return out;
}

}  // namespace

PlaybackCalibration read_playback_calibration(const std::string& path) {
  const calibration::CalibrationReport report = runfolder::read_calibration_json(path);
  if (!report.verdict.accepted) {
    throw InputError(fmt::format("{}: holds a REJECTED calibration ({}): recalibrate, or play without --calibration",
                                 path, reasons_text(report.verdict)));
  }
  if (!(report.field_ut > 0.0) || !std::isfinite(report.field_ut)) {
    throw InputError(fmt::format("{}: field_ut must be a positive number of uT (got {}): recalibrate or fix the file",
                                 path, report.field_ut));
  }
  PlaybackCalibration out;
  out.models.push_back({.method = "scalar", .constants = report.fit.constants, .field_ut = report.field_ut, .rotation = std::nullopt});
  if (report.vector) {
    if (report.vector->verdict.accepted) {
      out.models.push_back({.method = "vector", .constants = report.vector->fit.constants, .field_ut = report.field_ut,
                            .rotation = report.vector->rotation});
    } else {
      out.notes.push_back(fmt::format("{}: its vector calibration was rejected ({}); only the scalar model is checked",
                                      path, reasons_text(report.vector->verdict)));
    }
  }
  return out;
}

}  // namespace helmcal::sequencer
