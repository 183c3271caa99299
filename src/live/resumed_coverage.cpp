#include "live/resumed_coverage.hpp"

#include <filesystem>
#include <map>
#include <tuple>
#include <vector>

#include "runfolder/json_values.hpp"
#include "runfolder/measurements_file.hpp"

namespace helmcal::live {

// A vector as the page reads it: [x, y, z], a non-finite component null.
using runfolder::vec3_json;

using nlohmann::json;

namespace {

struct Point {
  std::string sweep, sensor;
  Eigen::Vector3d target_ut = Eigen::Vector3d::Zero();
  Eigen::Vector3d sum_ut = Eigen::Vector3d::Zero();
  int samples = 0;
};

}  // namespace

json coverage_from_measurements(const std::string& measurements_csv) {
  std::vector<Point> points;
  // (sensor, sweep, point) -> points: each sensor's rows of a point are its own entry.
  std::map<std::tuple<std::string, std::string, long>, std::size_t> index;
  // A torn last row (the run is being written, or was killed mid-point) adds nothing.
  for (const runfolder::MeasurementRow& row : runfolder::read_measurements_so_far(measurements_csv)) {
    const auto [it, added] = index.try_emplace({row.sensor, row.orientation, row.point}, points.size());
    if (added) points.push_back({row.orientation, row.sensor, row.target_sensor_ut, Eigen::Vector3d::Zero(), 0});
    if (!row.usable()) continue;
    Point& p = points[it->second];
    p.sum_ut += row.field_ut;
    ++p.samples;
  }
  json out = json::array();
  for (const Point& p : points) {
    const json measured = p.samples > 0 ? vec3_json(p.sum_ut / p.samples) : json(nullptr);
    out.push_back({{"sweep", p.sweep}, {"sensor", p.sensor}, {"target_ut", vec3_json(p.target_ut)}, {"measured_ut", measured}});
  }
  return out;
}

json resumed_coverage_event(const std::string& run_dir) {
  return {{"type", "coverage"},
          {"coverage", coverage_from_measurements(
                           (std::filesystem::path(run_dir) / runfolder::MeasurementsFile::kFileName).string())}};
}

}  // namespace helmcal::live
