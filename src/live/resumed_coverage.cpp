#include "live/resumed_coverage.hpp"

#include <array>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

namespace helmcal::live {

using nlohmann::json;

namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cols;
  std::stringstream s(line);
  for (std::string c; std::getline(s, c, ',');) cols.push_back(c);
  return cols;
}

struct Point {
  std::string sweep;
  std::array<double, 3> target_ut{};
  std::array<double, 3> sum_ut{};
  int samples = 0;
};

}  // namespace

json coverage_from_measurements(const std::string& measurements_csv) {
  std::ifstream in(measurements_csv);
  std::string line;
  std::map<std::string, std::size_t> column;   // by the header's names (src/sequencer/measurements.cpp)
  std::vector<Point> points;
  std::map<std::pair<std::string, long>, std::size_t> index;   // (sweep, point) -> points
  const char* names[] = {"orientation", "point", "target_sensor_x_ut", "target_sensor_y_ut", "target_sensor_z_ut",
                         "x_ut", "y_ut", "z_ut", "overflow", "invalid"};
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const auto cols = split(line);
    if (column.empty()) {
      for (std::size_t i = 0; i < cols.size(); ++i) column[cols[i]] = i;
      for (const char* n : names)
        if (!column.count(n)) return json::array();   // not a measurements file this code knows
      continue;
    }
    try {
      const auto at = [&](const char* n) -> const std::string& { return cols.at(column.at(n)); };
      // Every field first, so a torn row adds nothing.
      const std::pair<std::string, long> key{at("orientation"), std::stol(at("point"))};
      const std::array<double, 3> target{std::stod(at("target_sensor_x_ut")), std::stod(at("target_sensor_y_ut")),
                                         std::stod(at("target_sensor_z_ut"))};
      const std::array<double, 3> b{std::stod(at("x_ut")), std::stod(at("y_ut")), std::stod(at("z_ut"))};
      const bool valid = at("overflow") == "0" && at("invalid") == "0";
      auto [it, added] = index.try_emplace(key, points.size());
      if (added) points.push_back({key.first, target, {}, 0});
      if (!valid) continue;
      Point& p = points[it->second];
      for (int i = 0; i < 3; ++i) p.sum_ut[i] += b[i];
      ++p.samples;
    } catch (const std::exception&) {
      continue;   // a torn or short row
    }
  }
  json out = json::array();
  for (const Point& p : points) {
    json measured = nullptr;
    if (p.samples > 0) measured = {p.sum_ut[0] / p.samples, p.sum_ut[1] / p.samples, p.sum_ut[2] / p.samples};
    out.push_back({{"sweep", p.sweep}, {"target_ut", p.target_ut}, {"measured_ut", measured}});
  }
  return out;
}

json resumed_coverage_event(const std::string& run_dir) {
  return {{"type", "coverage"},
          {"coverage", coverage_from_measurements((std::filesystem::path(run_dir) / "measurements.csv").string())}};
}

}  // namespace helmcal::live
