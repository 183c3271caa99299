#include "runfolder/alignment_file.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>

#include "common/durable_file.hpp"
#include "common/error.hpp"

namespace helmcal::runfolder {

using nlohmann::json;

AlignmentFile alignment_file(const std::vector<calibration::AlignmentSensor>& sensors,
                             const std::vector<calibration::RelativeAlignment>& pairs) {
  constexpr double kDeg = 180.0 / std::numbers::pi;
  AlignmentFile f;
  for (const calibration::AlignmentSensor& s : sensors) {
    const Vec3 sigma_deg = s.rotation_covariance_rad2.diagonal().cwiseMax(0.0).cwiseSqrt() * kDeg;
    f.sensors.push_back({s.name, s.rotation,
                         s.rotation_covariance_rad2.allFinite()
                             ? sigma_deg
                             : Vec3::Constant(std::numeric_limits<double>::quiet_NaN()),
                         s.rotation_covariance_rad2});
  }
  for (const calibration::RelativeAlignment& p : pairs) {
    f.pairs.push_back({p.sensor_a, p.sensor_b, p.rotation, p.axis, p.angle_deg, p.sigma_deg,
                       p.residual.rms_ut, p.residual.max_ut, p.residual.per_point_ut});
  }
  return f;
}

std::vector<calibration::RelativeAlignment> relative_alignments(const AlignmentFile& file) {
  constexpr double kRad = std::numbers::pi / 180.0;
  auto find = [&](const std::string& name) -> const AlignmentSensorRecord* {
    for (const AlignmentSensorRecord& s : file.sensors)
      if (s.name == name) return &s;
    return nullptr;
  };
  std::vector<calibration::RelativeAlignment> out;
  for (const AlignmentPairRecord& p : file.pairs) {
    calibration::RelativeAlignment r;
    r.sensor_a = p.sensor_a;
    r.sensor_b = p.sensor_b;
    r.rotation = p.rotation;
    r.axis = p.axis;
    r.angle_deg = p.angle_deg;
    r.sigma_deg = p.sigma_deg;
    const AlignmentSensorRecord* a = find(p.sensor_a);
    const AlignmentSensorRecord* b = find(p.sensor_b);
    if (a && b)
      r.covariance_rad2 = a->rotation.transpose() *
                          (a->rotation_covariance_rad2 + b->rotation_covariance_rad2) * a->rotation;
    else
      r.covariance_rad2 = (p.sigma_deg * kRad).cwiseProduct(p.sigma_deg * kRad).asDiagonal();
    r.residual.per_point_ut = p.residual_ut;
    r.residual.rms_ut = p.residual_rms_ut;
    r.residual.max_ut = p.residual_max_ut;
    out.push_back(std::move(r));
  }
  return out;
}

void to_json(json& j, const AlignmentFile& f) {
  json sensors = json::array();
  for (const AlignmentSensorRecord& s : f.sensors) {
    sensors.push_back({{"name", s.name},
                       {"rotation", mat3_json(s.rotation)},
                       {"rotation_sigma_deg", vec3_json(s.rotation_sigma_deg)},
                       {"rotation_covariance_rad2", mat3_json(s.rotation_covariance_rad2)}});
  }
  json pairs = json::array();
  for (const AlignmentPairRecord& p : f.pairs) {
    json residuals = json::array();
    for (double r : p.residual_ut) residuals.push_back(number_json(r));
    pairs.push_back({{"sensor_a", p.sensor_a},
                     {"sensor_b", p.sensor_b},
                     {"rotation", mat3_json(p.rotation)},
                     {"axis", vec3_json(p.axis)},
                     {"angle_deg", number_json(p.angle_deg)},
                     {"sigma_deg", vec3_json(p.sigma_deg)},
                     {"residual_rms_ut", number_json(p.residual_rms_ut)},
                     {"residual_max_ut", number_json(p.residual_max_ut)},
                     {"residual_ut", residuals}});
  }
  j = {{"schema_version", f.schema_version}, {"sensors", sensors}, {"pairs", pairs}};
}

void from_json(const json& j, AlignmentFile& f) {
  f.schema_version = read_schema_version(j, AlignmentFile::kFileName);
  f.sensors.clear();
  for (const json& s : array_at(j, "sensors")) {
    f.sensors.push_back({s.at("name").get<std::string>(), mat3_from(s.at("rotation")),
                         vec3_from(s.at("rotation_sigma_deg")), mat3_from(s.at("rotation_covariance_rad2"))});
  }
  f.pairs.clear();
  for (const json& p : array_at(j, "pairs")) {
    AlignmentPairRecord r;
    r.sensor_a = p.at("sensor_a").get<std::string>();
    r.sensor_b = p.at("sensor_b").get<std::string>();
    r.rotation = mat3_from(p.at("rotation"));
    r.axis = vec3_from(p.at("axis"));
    r.angle_deg = number_from(p.at("angle_deg"));
    r.sigma_deg = vec3_from(p.at("sigma_deg"));
    r.residual_rms_ut = number_from(p.at("residual_rms_ut"));
    r.residual_max_ut = number_from(p.at("residual_max_ut"));
    for (const json& v : array_at(p, "residual_ut")) r.residual_ut.push_back(number_from(v));
    for (const std::string* name : {&r.sensor_a, &r.sensor_b}) {
      bool listed = false;
      for (const AlignmentSensorRecord& s : f.sensors) listed = listed || s.name == *name;
      if (!listed)
        throw InputError(fmt::format("{}: the pair {}-{} names the sensor '{}', which is not under "
                                     "\"sensors\"", AlignmentFile::kFileName, r.sensor_a, r.sensor_b, *name));
    }
    f.pairs.push_back(std::move(r));
  }
}

void write_alignment_file(const std::string& path, const AlignmentFile& f) {
  write_file_atomically(path, file_text(f));
}

AlignmentFile read_alignment_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw InputError(fmt::format("{}: cannot read it: give the alignment.json of a run folder whose "
                                 "calibrate step calibrated two or more sensors", path));
  }
  std::ostringstream text;
  text << in.rdbuf();
  try {
    return json::parse(text.str()).get<AlignmentFile>();
  } catch (const InputError& e) {  // a schema_version this helmcal does not read, an unknown sensor
    throw InputError(fmt::format("{}: {}", path, e.what()));
  } catch (const json::exception& e) {
    throw InputError(fmt::format("{}: not a readable alignment.json ({}): give the alignment.json "
                                 "helmcal wrote, or calibrate the run's sensors again", path, e.what()));
  }
}

}  // namespace helmcal::runfolder
