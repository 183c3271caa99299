#include "live/preview.hpp"
#include "runfolder/json_values.hpp"

#include <map>

#include "calibration/calibrate.hpp"
#include "calibration/inverse_model.hpp"
#include "runfolder/measurements_file.hpp"

namespace helmcal::live {

// A vector as the page reads it: [x, y, z], a non-finite component null.
using runfolder::vec3_json;

using nlohmann::json;

json preview_of(const std::string& measurements_csv, const std::string& after_sweep) {
  json p{{"after_sweep", after_sweep}, {"points", 0}};
  std::vector<runfolder::MeasurementRow> rows;
  try {
    rows = runfolder::read_measurements(measurements_csv);
  } catch (const std::exception& e) {
    p["note"] = std::string("measurements.csv could not be read: ") + e.what();
    return {{"type", "preview"}, {"preview", p}};
  }
  // The primary's fit: its rows come first in each point (a campaign of several sensors records
  // them all in the one file). Another sensor's rows would be a second magnetometer averaged in.
  const std::string sensor = rows.empty() ? std::string() : rows.front().sensor;
  if (!rows.empty()) p["sensor"] = sensor;
  // One id per (sweep, point): calibrate() averages a point's samples.
  std::map<std::pair<std::string, long>, long> ids;
  std::map<long, Eigen::Vector3d> targets_ut;
  std::vector<calibration::Sample> samples;
  double field_ut = 0.0;
  for (const auto& r : rows) {
    if (r.invalid || r.sensor != sensor) continue;
    const auto key = std::make_pair(r.orientation, r.point);
    const auto [it, added] = ids.emplace(key, static_cast<long>(ids.size()));
    if (added) {
      field_ut += r.target_sensor_ut.norm();
      targets_ut[it->second] = r.target_sensor_ut;
    }
    calibration::Sample s;
    s.reading_ut = r.field_ut;
    s.point = it->second;
    s.applied_ut = r.target_sensor_ut;
    s.overflow = r.overflow;
    samples.push_back(s);
  }
  p["points"] = ids.size();
  if (static_cast<int>(ids.size()) < calibration::kMinimumPoints) {
    p["note"] = "fewer points than the 13 a fit needs";
    return {{"type", "preview"}, {"preview", p}};
  }
  calibration::CalibrationOptions options;
  options.field_ut = field_ut / static_cast<double>(ids.size());   // the sweeps' magnitude
  try {
    const calibration::CalibrationReport r = calibration::calibrate(samples, options);
    p["field_ut"] = options.field_ut;
    p["residual_std_ut"] = r.after.std_ut;
    p["residual_pp_ut"] = r.after.pp_ut;
    p["before_std_ut"] = r.before.std_ut;
    p["noise_floor_ut"] = r.noise_floor_ut;
    // The residual map: each point's |corrected| - |B| on its target direction.
    std::map<long, std::pair<Eigen::Vector3d, int>> sums;
    for (const auto& s : samples) {
      if (s.overflow || !s.reading_ut.allFinite()) continue;
      auto& [sum, n] = sums[s.point];
      if (n == 0) sum.setZero();
      sum += s.reading_ut;
      ++n;
    }
    json residuals = json::array();
    for (const auto& [key, id] : ids) {
      const auto it = sums.find(id);
      if (it == sums.end()) continue;
      const Eigen::Vector3d raw = it->second.first / it->second.second / options.field_ut;
      const double residual_ut = (calibration::correct(r.fit.constants, raw).norm() - 1.0) * options.field_ut;
      residuals.push_back({{"sweep", key.first}, {"target_ut", vec3_json(targets_ut[id])}, {"residual_ut", residual_ut}});
    }
    p["residuals"] = std::move(residuals);
  } catch (const std::exception& e) {
    p["note"] = std::string("no preview fit: ") + e.what();
  }
  return {{"type", "preview"}, {"preview", p}};
}

std::optional<json> preview_after_sweep(const json& event) {
  if (event.value("type", "") != "sweep_end" || !event.contains("sweep_end")) return std::nullopt;
  const json& s = event["sweep_end"];
  return preview_of(s.value("measurements", ""), s.value("name", ""));
}

}  // namespace helmcal::live
