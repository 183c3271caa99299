#pragma once
// Shared helpers of the report tests: a simulated sensor (the paper's Table I constants), a
// temporary folder, running a shell command and checking XML with xmllint.
#include <sys/wait.h>

#include <array>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "calibration/calibrate.hpp"
#include "calibration/inverse_model.hpp"
#include "calibration/sample.hpp"
#include "calibration/sphere_points.hpp"
#include "support/temp_dir.hpp"

namespace helmcal::report::test {

// 4 samples per point, per-axis Gaussian noise; the applied field (sensor frame) is recorded.
inline std::vector<calibration::Sample> simulated_samples(int points, double noise_ut,
                                                          std::uint64_t seed = 7,
                                                          double field_ut = 60.0) {
  const auto truth = calibration::Constants::paper_table1();
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, noise_ut);
  std::vector<calibration::Sample> out;
  int id = 0;
  for (const calibration::Vec3& u : calibration::equal_area_points(points)) {
    const calibration::Vec3 raw = calibration::distort(truth, u) * field_ut;
    for (int k = 0; k < 4; ++k) {
      calibration::Sample s;
      s.reading_ut = raw + calibration::Vec3(noise(rng), noise(rng), noise(rng));
      s.point = id;
      s.applied_ut = u * field_ut;
      out.push_back(s);
    }
    ++id;
  }
  return out;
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

inline void write_text(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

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

struct CommandResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

inline CommandResult run_command(const std::string& command) {
  CommandResult r;
  std::FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return r;
  std::array<char, 4096> buf{};
  std::size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) r.output.append(buf.data(), n);
  const int status = ::pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

inline std::string quoted(const std::filesystem::path& p) { return "'" + p.string() + "'"; }

// xmllint's verdict (empty when the file is well-formed XML).
inline std::string xml_problems(const std::filesystem::path& file) {
  const CommandResult r = run_command("xmllint --noout " + quoted(file));
  return r.exit_code == 0 ? std::string() : "xmllint exit " + std::to_string(r.exit_code) + ": " + r.output;
}

inline std::string xml_problems_of_text(const std::string& xml, const std::string& tag) {
  TempDir dir("xml-" + tag);
  const auto file = dir.path() / (tag + ".svg");
  write_text(file, xml);
  return xml_problems(file);
}

}  // namespace helmcal::report::test
