#include "runfolder/calibration_file.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>

#include "common/error.hpp"
#include "common/version.hpp"
#include "common/durable_file.hpp"
#include "runfolder/json_values.hpp"
#include "runfolder/schema.hpp"

namespace helmcal::runfolder {

using nlohmann::json;
using namespace calibration;

namespace {

json constants_json(const Constants& k) {
  return {{"C", vec3_json(k.C)},
          {"B", vec3_json(k.B)},
          {"A", vec3_json(k.A)},
          {"O", {{"yx", number_json(k.O_yx)}, {"zy", number_json(k.O_zy)}, {"zx", number_json(k.O_zx)}}}};
}

json stats_json(const ErrorStats& s) {
  return {{"delta_min", number_json(s.delta_min)}, {"delta_max", number_json(s.delta_max)},
          {"pp_ut", number_json(s.pp_ut)},         {"std_ut", number_json(s.std_ut)},
          {"mean_ut", number_json(s.mean_ut)}};
}

json matrix_json(const ParameterMatrix& m) {
  json rows = json::array();
  for (int i = 0; i < kParameterCount; ++i) {
    json row = json::array();
    for (int j = 0; j < kParameterCount; ++j) row.push_back(number_json(m(i, j)));
    rows.push_back(row);
  }
  return rows;
}

// The 5-fold cross-validation of one method (calibration/cross_validation.hpp).
json cross_validation_json(const CrossValidation& cv) {
  return {{"in_sample_rms_ut", number_json(cv.in_sample_rms_ut)},
          {"held_out_rms_ut", number_json(cv.held_out_rms_ut)},
          {"ratio", number_json(cv.ratio)},
          {"expected_ratio", number_json(cv.expected_ratio)},
          {"limit_ratio", number_json(cv.limit_ratio)},
          {"residuals", cv.residuals},
          {"parameters", cv.parameters},
          {"folds_used", cv.folds_used},
          {"flagged", cv.overfit}};
}

json solver_json(const FitResult& fit) {
  return {{"name", fit.solver}, {"iterations", fit.iterations}, {"converged", fit.converged},
          {"stop_reason", fit.stop_reason}};
}

json vector_json(const VectorReport& v) {
  json j;
  j["solver"] = solver_json(v.fit);
  j["constants"] = constants_json(v.fit.constants);
  j["sigma"] = constants_json(v.fit.sigma);
  j["rotation"] = {{"matrix", mat3_json(v.rotation)},
                   {"axis", vec3_json(v.rotation_axis)},
                   {"angle_deg", number_json(v.rotation_angle_deg)},
                   {"sigma_deg", vec3_json(v.rotation_sigma_deg)}};
  if (v.residual_field_ut) j["residual_field_ut"] = vec3_json(*v.residual_field_ut);
  if (v.residual_field_sigma_ut) j["residual_field_sigma_ut"] = vec3_json(*v.residual_field_sigma_ut);
  j["metrics"] = {{"rms_ut", number_json(v.metrics.rms_ut)},
                  {"max_ut", number_json(v.metrics.max_ut)},
                  {"heading_rms_deg", number_json(v.metrics.heading_rms_deg)},
                  {"heading_max_deg", number_json(v.metrics.heading_max_deg)}};
  j["noise_floor_ut"] = number_json(v.noise_floor_ut);
  j["accepted"] = v.verdict.accepted;
  j["reasons"] = v.verdict.reasons;
  if (v.cross_validation) j["cross_validation"] = cross_validation_json(*v.cross_validation);
  return j;
}

json ellipsoid_json(const EllipsoidReport& e) {
  json j = {{"offset_ut", vec3_json(e.offset_ut)},
          {"matrix", mat3_json(e.matrix)},
          {"metrics",
           {{"std_ut", number_json(e.metrics.std_ut)},
            {"pp_ut", number_json(e.metrics.pp_ut)},
            {"rms_ut", number_json(e.metrics.rms_ut)},
            {"heading_max_deg", number_json(e.metrics.heading_max_deg)}}}};
  if (e.cross_validation) j["cross_validation"] = cross_validation_json(*e.cross_validation);
  return j;
}

json heading_json(const HeadingStats& h) {
  return {{"max_deg", number_json(h.max_deg)}, {"rms_deg", number_json(h.rms_deg)}};
}

// Reading: every access names the key path in the error.
struct CalibrationReader {
  const std::string& path;
  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw InputError(path + ": key '" + key + "' " + what +
                     "; the file is not a calibration.json written by helmcal calibrate");
  }
  const json& at(const json& j, const std::string& key, const std::string& where) const {
    if (!j.is_object() || !j.contains(key)) fail(where + key, "is missing");
    return j.at(key);
  }
  double number(const json& j, const std::string& key, const std::string& where = "") const {
    const json& v = at(j, key, where);
    if (v.is_null()) return std::numeric_limits<double>::quiet_NaN();
    if (!v.is_number()) fail(where + key, "must be a number");
    return v.get<double>();
  }
  Vec3 vec(const json& j, const std::string& key, const std::string& where) const {
    const json& v = at(j, key, where);
    if (!v.is_array() || v.size() != 3) fail(where + key, "must be an array of 3 numbers");
    Vec3 out;
    for (int i = 0; i < 3; ++i) {
      if (v[i].is_null()) out(i) = std::numeric_limits<double>::quiet_NaN();
      else if (v[i].is_number()) out(i) = v[i].get<double>();
      else fail(where + key, "must be an array of 3 numbers");
    }
    return out;
  }
  Constants constants(const json& j, const std::string& key) const { return constants_at(at(j, key, ""), key); }
  ErrorStats stats(const json& j, const std::string& key) const {
    const json& s = at(j, key, "metrics.");
    const std::string w = "metrics." + key + ".";
    ErrorStats e;
    e.delta_min = number(s, "delta_min", w);
    e.delta_max = number(s, "delta_max", w);
    e.pp_ut = number(s, "pp_ut", w);
    e.std_ut = number(s, "std_ut", w);
    if (s.contains("mean_ut")) e.mean_ut = number(s, "mean_ut", w);
    return e;
  }
  Eigen::Matrix3d matrix3(const json& j, const std::string& key, const std::string& where) const {
    const json& v = at(j, key, where);
    if (!v.is_array() || v.size() != 3) fail(where + key, "must be a 3x3 array");
    Eigen::Matrix3d m;
    for (int i = 0; i < 3; ++i) {
      const Vec3 row = vec(v, i, where + key);
      m.row(i) = row.transpose();
    }
    return m;
  }
  Vec3 vec(const json& rows, int i, const std::string& where) const {
    const json& v = rows[i];
    if (!v.is_array() || v.size() != 3) fail(where, "must be a 3x3 array");
    Vec3 out;
    for (int c = 0; c < 3; ++c)
      out(c) = v[c].is_number() ? v[c].get<double>() : std::numeric_limits<double>::quiet_NaN();
    return out;
  }
  bool boolean(const json& j, const std::string& key, const std::string& where) const {
    const json& v = at(j, key, where);
    if (!v.is_boolean()) fail(where + key, "must be true or false");
    return v.get<bool>();
  }
  std::vector<std::string> strings(const json& j, const std::string& key,
                                   const std::string& where) const {
    const json& v = at(j, key, where);
    if (!v.is_array()) fail(where + key, "must be a list of strings");
    std::vector<std::string> out;
    for (const json& s : v) {
      if (!s.is_string()) fail(where + key, "must be a list of strings");
      out.push_back(s.get<std::string>());
    }
    return out;
  }
  Constants constants_at(const json& c, const std::string& key) const {
    Constants k;
    k.C = vec(c, "C", key + ".");
    k.B = vec(c, "B", key + ".");
    k.A = vec(c, "A", key + ".");
    const json& o = at(c, "O", key + ".");
    k.O_yx = number(o, "yx", key + ".O.");
    k.O_zy = number(o, "zy", key + ".O.");
    k.O_zx = number(o, "zx", key + ".O.");
    return k;
  }
  CrossValidation cross_validation(const json& j, const std::string& where) const {
    const json& c = at(j, "cross_validation", where);
    const std::string w = where + "cross_validation.";
    CrossValidation cv;
    cv.in_sample_rms_ut = number(c, "in_sample_rms_ut", w);
    cv.held_out_rms_ut = number(c, "held_out_rms_ut", w);
    cv.ratio = number(c, "ratio", w);
    cv.expected_ratio = number(c, "expected_ratio", w);
    cv.limit_ratio = number(c, "limit_ratio", w);
    cv.residuals = static_cast<int>(number(c, "residuals", w));
    cv.parameters = static_cast<int>(number(c, "parameters", w));
    cv.folds_used = static_cast<int>(number(c, "folds_used", w));
    cv.overfit = boolean(c, "flagged", w);
    return cv;
  }
  VectorReport vector_report(const json& v) const {
    VectorReport out;
    const json& solver = at(v, "solver", "vector.");
    if (solver.contains("name") && solver["name"].is_string())
      out.fit.solver = solver["name"].get<std::string>();
    out.fit.iterations = static_cast<int>(number(solver, "iterations", "vector.solver."));
    out.fit.converged = boolean(solver, "converged", "vector.solver.");
    if (solver.contains("stop_reason") && solver["stop_reason"].is_string())
      out.fit.stop_reason = solver["stop_reason"].get<std::string>();
    out.fit.constants = constants_at(at(v, "constants", "vector."), "vector.constants");
    out.fit.sigma = constants_at(at(v, "sigma", "vector."), "vector.sigma");
    const json& rot = at(v, "rotation", "vector.");
    out.rotation = matrix3(rot, "matrix", "vector.rotation.");
    out.rotation_axis = vec(rot, "axis", "vector.rotation.");
    out.rotation_angle_deg = number(rot, "angle_deg", "vector.rotation.");
    out.rotation_sigma_deg = vec(rot, "sigma_deg", "vector.rotation.");
    if (v.contains("residual_field_ut")) out.residual_field_ut = vec(v, "residual_field_ut", "vector.");
    if (v.contains("residual_field_sigma_ut"))
      out.residual_field_sigma_ut = vec(v, "residual_field_sigma_ut", "vector.");
    const json& m = at(v, "metrics", "vector.");
    out.metrics.rms_ut = number(m, "rms_ut", "vector.metrics.");
    out.metrics.max_ut = number(m, "max_ut", "vector.metrics.");
    out.metrics.heading_rms_deg = number(m, "heading_rms_deg", "vector.metrics.");
    out.metrics.heading_max_deg = number(m, "heading_max_deg", "vector.metrics.");
    out.noise_floor_ut = number(v, "noise_floor_ut", "vector.");
    out.verdict.accepted = boolean(v, "accepted", "vector.");
    out.verdict.reasons = strings(v, "reasons", "vector.");
    if (v.contains("cross_validation")) out.cross_validation = cross_validation(v, "vector.");
    return out;
  }
  EllipsoidReport ellipsoid_report(const json& e) const {
    EllipsoidReport out;
    out.offset_ut = vec(e, "offset_ut", "ellipsoid.");
    out.matrix = matrix3(e, "matrix", "ellipsoid.");
    const json& m = at(e, "metrics", "ellipsoid.");
    out.metrics.std_ut = number(m, "std_ut", "ellipsoid.metrics.");
    out.metrics.pp_ut = number(m, "pp_ut", "ellipsoid.metrics.");
    out.metrics.rms_ut = number(m, "rms_ut", "ellipsoid.metrics.");
    out.metrics.heading_max_deg = number(m, "heading_max_deg", "ellipsoid.metrics.");
    if (e.contains("cross_validation")) out.cross_validation = cross_validation(e, "ellipsoid.");
    return out;
  }
  ParameterMatrix matrix(const json& j, const std::string& key) const {
    ParameterMatrix m = ParameterMatrix::Zero();
    if (!j.contains(key)) return m;  // optional for hand-written files
    const json& v = j.at(key);
    if (!v.is_array() || v.size() != kParameterCount) fail(key, "must be a 12x12 array");
    for (int i = 0; i < kParameterCount; ++i) {
      if (!v[i].is_array() || v[i].size() != kParameterCount) fail(key, "must be a 12x12 array");
      for (int c = 0; c < kParameterCount; ++c)
        m(i, c) = v[i][c].is_number() ? v[i][c].get<double>()
                                      : std::numeric_limits<double>::quiet_NaN();
    }
    return m;
  }
};

}  // namespace

std::string calibration_json_text(const CalibrationReport& r) {
  json j;
  j["schema_version"] = kSchemaVersion;
  j["helmcal_version"] = helmcal::version();
  j["field_ut"] = number_json(r.field_ut);
  j["field_source"] = r.field_source;
  if (r.field_place)
    j["field_igrf"] = {{"latitude_deg", number_json(r.field_place->latitude_deg)},
                       {"longitude_deg", number_json(r.field_place->longitude_deg)},
                       {"altitude_km", number_json(r.field_place->altitude_km)},
                       {"date", r.field_place->date},
                       {"decimal_year", number_json(r.field_place->decimal_year)}};
  // Where the solver started (calibration/closed_form_start.hpp): "ellipsoid", "sphere" or
  // "identity", and the hard-iron centre that start implies, in uT.
  j["start_method"] = r.fit.start_method;
  j["start_centre_ut"] = vec3_json(r.fit.start_centre * r.field_ut);
  j["solver"] = solver_json(r.fit);
  j["constants"] = constants_json(r.fit.constants);
  j["sigma"] = constants_json(r.fit.sigma);
  j["metrics"] = {{"before", stats_json(r.before)}, {"after", stats_json(r.after)}};
  j["noise_floor_ut"] = number_json(r.noise_floor_ut);
  j["noise_sigma_ut"] = number_json(r.noise_sigma_ut);
  j["noise_source"] = r.noise_source;
  j["residual_to_floor"] = number_json(r.residual_to_floor);
  j["residual_sigma"] = number_json(r.fit.residual_sigma);
  j["accepted"] = r.verdict.accepted;
  j["reasons"] = r.verdict.reasons;
  j["points"] = r.points;
  j["samples_used"] = r.samples_used;
  j["rejected"] = {{"non_finite", r.rejected_non_finite}, {"overflow", r.rejected_overflow}};
  json order = json::array();
  for (int i = 0; i < kParameterCount; ++i) order.push_back(parameter_name(i));
  j["parameter_order"] = order;
  j["covariance"] = matrix_json(r.fit.covariance);
  j["correlation"] = matrix_json(r.fit.correlation);
  json history = json::array();
  for (const HistoryEntry& h : r.fit.history)
    history.push_back({{"iteration", h.iteration},
                       {"delta_min", number_json(h.delta_min)},
                       {"delta_max", number_json(h.delta_max)},
                       {"delta_std", number_json(h.delta_std)},
                       {"loss", number_json(h.loss)}});
  j["history"] = history;
  if (r.heading_before || r.heading_offsets_only || r.heading_after) {
    json h = json::object();
    if (r.heading_before) h["before"] = heading_json(*r.heading_before);
    if (r.heading_offsets_only) h["offsets_only"] = heading_json(*r.heading_offsets_only);
    if (r.heading_after) h["after"] = heading_json(*r.heading_after);
    j["heading"] = h;
  }
  j["coverage"] = {{"largest_empty_cap_deg", number_json(r.coverage.largest_empty_cap_deg)},
                   {"grid_fraction", number_json(r.coverage.grid_fraction)}};
  if (r.cross_validation) j["cross_validation"] = cross_validation_json(*r.cross_validation);
  if (r.vector) j["vector"] = vector_json(*r.vector);
  if (r.ellipsoid) j["ellipsoid"] = ellipsoid_json(*r.ellipsoid);
  // (A named key, not a structured binding: clang 14 cannot capture one in the lambda.)
  for (const auto& item : j.items()) {
    const std::string key = item.key();
    if (std::find_if(CalibrationFile::kKeys.begin(), CalibrationFile::kKeys.end(),
                     [&](const char* k) { return key == k; }) == CalibrationFile::kKeys.end())
      throw std::logic_error("calibration.json: key '" + key + "' is not in CalibrationFile::kKeys");
  }
  return j.dump(2) + "\n";
}

void write_calibration_json(const std::string& path, const CalibrationReport& report) {
  write_file_atomically(path, calibration_json_text(report));
}

CalibrationReport read_calibration_json(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open the calibration file; check the path");
  json j;
  try {
    j = json::parse(in);
  } catch (const json::parse_error& e) {
    throw InputError(path + ": not valid JSON (" + std::string(e.what()) +
                     "); use the calibration.json that helmcal calibrate wrote");
  }
  read_schema_version(j, path.c_str());
  const CalibrationReader rd{path};
  CalibrationReport r;
  r.field_ut = rd.number(j, "field_ut");
  const json& solver = rd.at(j, "solver", "");
  const json& name = rd.at(solver, "name", "solver.");
  if (!name.is_string()) rd.fail("solver.name", "must be a string");
  r.fit.solver = name.get<std::string>();
  r.fit.iterations = static_cast<int>(rd.number(solver, "iterations", "solver."));
  const json& converged = rd.at(solver, "converged", "solver.");
  if (!converged.is_boolean()) rd.fail("solver.converged", "must be true or false");
  r.fit.converged = converged.get<bool>();
  if (solver.contains("stop_reason") && solver["stop_reason"].is_string())
    r.fit.stop_reason = solver["stop_reason"].get<std::string>();
  r.fit.constants = rd.constants(j, "constants");
  r.fit.sigma = rd.constants(j, "sigma");
  const json& metrics = rd.at(j, "metrics", "");
  r.before = rd.stats(metrics, "before");
  r.after = rd.stats(metrics, "after");
  r.noise_floor_ut = rd.number(j, "noise_floor_ut");
  const json& accepted = rd.at(j, "accepted", "");
  if (!accepted.is_boolean()) rd.fail("accepted", "must be true or false");
  r.verdict.accepted = accepted.get<bool>();
  const json& reasons = rd.at(j, "reasons", "");
  if (!reasons.is_array()) rd.fail("reasons", "must be a list of strings");
  for (const json& s : reasons) {
    if (!s.is_string()) rd.fail("reasons", "must be a list of strings");
    r.verdict.reasons.push_back(s.get<std::string>());
  }
  // The rest is optional, so a hand-written file with only the model's keys still applies.
  // Added with the closed-form start; a file written before has neither, and its sources stay unknown (empty).
  r.field_source.clear();
  if (j.contains("field_source")) {
    if (!j["field_source"].is_string()) rd.fail("field_source", "must be a string");
    r.field_source = j["field_source"].get<std::string>();
  }
  if (j.contains("field_igrf")) {
    const json& g = j["field_igrf"];
    FieldPlace place;
    place.latitude_deg = rd.number(g, "latitude_deg", "field_igrf.");
    place.longitude_deg = rd.number(g, "longitude_deg", "field_igrf.");
    place.altitude_km = rd.number(g, "altitude_km", "field_igrf.");
    const json& date = rd.at(g, "date", "field_igrf.");
    if (!date.is_string()) rd.fail("field_igrf.date", "must be a string");
    place.date = date.get<std::string>();
    place.decimal_year = rd.number(g, "decimal_year", "field_igrf.");
    r.field_place = place;
  }
  if (j.contains("start_method")) {
    if (!j["start_method"].is_string()) rd.fail("start_method", "must be a string");
    r.fit.start_method = j["start_method"].get<std::string>();
  }
  if (j.contains("start_centre_ut") && r.field_ut > 0.0)
    r.fit.start_centre = rd.vec(j, "start_centre_ut", "") / r.field_ut;
  if (j.contains("noise_sigma_ut")) r.noise_sigma_ut = rd.number(j, "noise_sigma_ut");
  if (j.contains("noise_source") && j["noise_source"].is_string())
    r.noise_source = j["noise_source"].get<std::string>();
  if (j.contains("residual_to_floor")) r.residual_to_floor = rd.number(j, "residual_to_floor");
  if (j.contains("residual_sigma")) r.fit.residual_sigma = rd.number(j, "residual_sigma");
  if (j.contains("points")) r.points = static_cast<int>(rd.number(j, "points"));
  if (j.contains("samples_used")) r.samples_used = static_cast<int>(rd.number(j, "samples_used"));
  if (j.contains("rejected")) {
    r.rejected_non_finite = static_cast<int>(rd.number(j["rejected"], "non_finite", "rejected."));
    r.rejected_overflow = static_cast<int>(rd.number(j["rejected"], "overflow", "rejected."));
  }
  r.fit.covariance = rd.matrix(j, "covariance");
  r.fit.correlation = rd.matrix(j, "correlation");
  if (j.contains("history")) {
    const json& h = j["history"];
    if (!h.is_array()) rd.fail("history", "must be a list");
    for (const json& e : h) {
      HistoryEntry entry;
      entry.iteration = static_cast<int>(rd.number(e, "iteration", "history[]."));
      entry.delta_min = rd.number(e, "delta_min", "history[].");
      entry.delta_max = rd.number(e, "delta_max", "history[].");
      entry.delta_std = rd.number(e, "delta_std", "history[].");
      entry.loss = rd.number(e, "loss", "history[].");
      r.fit.history.push_back(entry);
    }
  }
  if (j.contains("heading")) {
    const json& h = j["heading"];
    auto one = [&](const char* key) -> std::optional<HeadingStats> {
      if (!h.contains(key)) return std::nullopt;
      const std::string w = std::string("heading.") + key + ".";
      return HeadingStats{rd.number(h[key], "max_deg", w), rd.number(h[key], "rms_deg", w)};
    };
    r.heading_before = one("before");
    r.heading_offsets_only = one("offsets_only");
    r.heading_after = one("after");
  }
  if (j.contains("coverage")) {
    r.coverage.largest_empty_cap_deg =
        rd.number(j["coverage"], "largest_empty_cap_deg", "coverage.");
    r.coverage.grid_fraction = rd.number(j["coverage"], "grid_fraction", "coverage.");
  }
  if (j.contains("cross_validation")) r.cross_validation = rd.cross_validation(j, "");
  if (j.contains("vector")) r.vector = rd.vector_report(j["vector"]);
  if (j.contains("ellipsoid")) r.ellipsoid = rd.ellipsoid_report(j["ellipsoid"]);
  return r;
}

}  // namespace helmcal::runfolder
