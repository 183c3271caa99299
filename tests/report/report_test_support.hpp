#pragma once
// Shared helpers of the report tests: the simulated Table I sensor in their words, a temporary
// folder and checking XML with xmllint.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "calibration/calibrate.hpp"
#include "calibration/inverse_model.hpp"
#include "calibration/preprocess.hpp"
#include "calibration/sample.hpp"
#include "calibration/sphere_points.hpp"
#include "report/point_errors.hpp"
#include "tests/calibration/simulated_data.hpp"
#include "tests/support/subprocess.hpp"
#include "tests/support/temp_dir.hpp"
#include "tests/support/text_file.hpp"

namespace helmcal::report::test {

// The Table I sensor of tests/calibration/simulated_data.hpp, in the report tests' words: 4 samples
// per point, per-axis Gaussian noise, the applied field recorded, sensor and fixture frames one.
inline std::vector<calibration::Sample> simulated_samples(int points, double noise_ut,
                                                          std::uint64_t seed = 7,
                                                          double field_ut = 60.0) {
  calibration::testing::SimulationSpec spec;
  spec.points = points;
  spec.samples_per_point = 4;
  spec.noise_ut = noise_ut;
  spec.seed = seed;
  spec.field_ut = field_ut;
  return calibration::testing::simulate(spec);
}

// The per-point means of `samples` as the figures take them: raw reading and applied field in uT.
inline std::vector<PointSample> point_samples(const std::vector<calibration::Sample>& samples) {
  const auto prepared = calibration::prepare(samples, 60.0, 1);
  std::vector<PointSample> out;
  for (std::size_t i = 0; i < prepared.raw.size(); ++i) out.push_back({prepared.raw[i] * 60.0, *prepared.applied[i] * 60.0});
  return out;
}

// How many times `what` occurs in `text` (overlaps counted).
inline int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

inline calibration::CalibrationReport simulated_report(const std::vector<calibration::Sample>& s) {
  calibration::CalibrationOptions options;
  options.field_ut = 60.0;
  return calibration::calibrate(s, options);
}

// dataset.csv as the sequencer writes it: point,x,y,z,bx,by,bz.
inline std::string dataset_csv(const std::vector<calibration::Sample>& samples) {
  std::ostringstream csv;
  csv.precision(10);
  csv << "point,x,y,z,bx,by,bz\n";
  for (const auto& s : samples) {
    csv << s.point << "," << s.reading_ut.x() << "," << s.reading_ut.y() << "," << s.reading_ut.z()
        << "," << s.applied_ut->x() << "," << s.applied_ut->y() << "," << s.applied_ut->z() << "\n";
  }
  return csv.str();
}

using test_support::TempDir;

using test_support::read_text;
using test_support::write_text;

// The rows of a CSV text, "#" comment lines and blank lines left out, split at commas.
inline std::vector<std::vector<std::string>> data_rows(const std::string& csv) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(csv);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> fields;
    std::stringstream s(line);
    std::string f;
    while (std::getline(s, f, ',')) fields.push_back(f);
    rows.push_back(fields);
  }
  return rows;
}

inline std::string quoted(const std::filesystem::path& p) { return "'" + p.string() + "'"; }

// xmllint's verdict (empty when the file is well-formed XML).
inline std::string xml_problems(const std::filesystem::path& file) {
  const test_support::RunResult r = test_support::run_shell("xmllint --noout " + quoted(file));
  return r.exit_code == 0 ? std::string() : "xmllint exit " + std::to_string(r.exit_code) + ": " + r.output;
}

inline std::string xml_problems_of_text(const std::string& xml, const std::string& tag) {
  TempDir dir("xml-" + tag);
  const auto file = dir.path() / (tag + ".svg");
  write_text(file, xml);
  return xml_problems(file);
}

}  // namespace helmcal::report::test
