// `helmcal calibrate DATA.csv`: the offline scalar calibration of one data set.
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "app/commands.hpp"
#include "app/process_heap.hpp"
#include "calibration/calibrate.hpp"
#include "calibration/cross_validation.hpp"
#include "calibration/ellipsoid.hpp"
#include "calibration/vector_calibration.hpp"
#include "common/error.hpp"
#include "orbit/igrf.hpp"
#include "orbit/utc_time.hpp"
#include "runfolder/calibration_file.hpp"
#include "runfolder/dataset_file.hpp"

namespace helmcal::app {

namespace {

struct CalibrateArgs {
  std::string data_path;
  std::string out_dir = ".";
  calibration::CalibrationOptions options;
  std::string method = "scalar";  // scalar | vector | ellipsoid | all
  double noise_ut = 0.0;
  CLI::Option* noise_option = nullptr;  // given or not: without it the noise is estimated
  CLI::Option* field_ut_option = nullptr;
  std::string field_igrf;  // LAT,LON,ALT_KM,DATE
};

// The field magnitude IGRF-14 gives at a place and date, for a recording made in the Earth's
// field: "LAT,LON,ALT_KM,DATE", degrees (geodetic, WGS-84), km above the ellipsoid, and the date
// as YYYY-MM-DD, a UTC time (YYYY-MM-DDTHH:MM:SSZ) or a decimal year (2025.5).
struct IgrfPlace {
  double latitude_deg = 0.0, longitude_deg = 0.0, altitude_km = 0.0, decimal_year = 0.0;
  std::string date;  // as written, for calibration.json's field_igrf
  double magnitude_ut = 0.0;
};

IgrfPlace field_from_igrf(const std::string& text) {
  const auto bad = [&](const std::string& what) {
    return InputError("--field-igrf '" + text + "': " + what +
                      "; write LAT,LON,ALT_KM,DATE, e.g. --field-igrf 48.15,17.11,0.14,2025-06-01 "
                      "(degrees, km above the WGS-84 ellipsoid, date YYYY-MM-DD or a decimal year)");
  };
  std::vector<std::string> parts;
  std::size_t from = 0;
  while (true) {
    const std::size_t comma = text.find(',', from);
    parts.push_back(text.substr(from, comma == std::string::npos ? std::string::npos : comma - from));
    if (comma == std::string::npos) break;
    from = comma + 1;
  }
  if (parts.size() != 4) throw bad(fmt::format("{} fields, not 4", parts.size()));
  const auto number = [&](const std::string& s, const char* name) {
    double v = 0.0;
    const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    if (s.empty() || r.ec != std::errc{} || r.ptr != s.data() + s.size() || !std::isfinite(v))
      throw bad(fmt::format("{} '{}' is not a number", name, s));
    return v;
  };
  IgrfPlace p;
  p.latitude_deg = number(parts[0], "latitude");
  p.longitude_deg = number(parts[1], "longitude");
  p.altitude_km = number(parts[2], "altitude");
  if (std::abs(p.latitude_deg) > 90.0) throw bad("latitude outside [-90, 90] deg");
  if (p.longitude_deg < -180.0 || p.longitude_deg > 360.0) throw bad("longitude outside [-180, 360] deg");
  if (p.altitude_km < -1.0 || p.altitude_km > 10000.0)
    throw bad("altitude outside [-1, 10000] km (it is in km, not m)");
  const std::string& date = parts[3];
  p.date = date;
  if (date.size() == 10 && date[4] == '-' && date[7] == '-') {
    p.decimal_year = orbit::decimal_year(orbit::parse_iso_utc(date + "T00:00:00Z", "--field-igrf date"));
  } else if (date.size() >= 19) {
    p.decimal_year = orbit::decimal_year(orbit::parse_iso_utc(date, "--field-igrf date"));
  } else {
    p.decimal_year = number(date, "date");
  }
  const orbit::Igrf& model = orbit::Igrf::igrf14();
  if (!(p.decimal_year >= model.first_year() && p.decimal_year <= model.last_year()))
    throw bad(fmt::format("date {:.3f} is outside IGRF-14's {:.0f} to {:.0f}", p.decimal_year,
                          model.first_year(), model.last_year()));
  p.magnitude_ut = model.field_ned_nt(p.decimal_year, p.latitude_deg, p.longitude_deg, p.altitude_km).norm() / 1000.0;
  return p;
}

// One line per method; a flagged fit is a warning, not a rejection (docs/calibration.md).
void print_cross_validation(const std::string& indent, const std::string& method,
                            const std::optional<calibration::CrossValidation>& cv) {
  if (!cv) return;
  fmt::print("{}held-out rms {:.4f} uT (in-sample {:.4f} uT, ratio {:.3f}, limit {:.3f})\n", indent,
             cv->held_out_rms_ut, cv->in_sample_rms_ut, cv->ratio, cv->limit_ratio);
  if (cv->overfit)
    fmt::print("{}warning: {}\n", indent, calibration::cross_validation_reason(method, *cv));
}

void print_summary(const calibration::CalibrationReport& r, const std::string& json_path) {
  using calibration::parameter_name;
  const calibration::ParameterVector k = r.fit.constants.to_vector();
  const calibration::ParameterVector s = r.fit.sigma.to_vector();
  std::printf("solver %s: %d %s, %s (%s)\n", r.fit.solver.c_str(), r.fit.iterations,
              r.fit.solver == "sgd" ? "epochs" : "iterations",
              r.fit.converged ? "converged" : "NOT converged", r.fit.stop_reason.c_str());
  // Where the figures came from, as calibration.json's field_source and start_method say it.
  if (r.field_place)
    std::printf("field: %.3f uT, field_source %s (IGRF-14 at %.4f deg N, %.4f deg E, %.3f km, %s)\n",
                r.field_ut, r.field_source.c_str(), r.field_place->latitude_deg,
                r.field_place->longitude_deg, r.field_place->altitude_km, r.field_place->date.c_str());
  else
    std::printf("field: %.3f uT, field_source %s (--field-ut)\n", r.field_ut, r.field_source.c_str());
  if (r.fit.start_method == "identity")
    std::printf("start: start_method identity (neither closed form fits these points)\n");
  else if (!r.fit.start_method.empty())
    std::printf("start: closed-form %s fit (start_method %s), hard-iron centre [%.3f, %.3f, %.3f] uT\n",
                r.fit.start_method.c_str(), r.fit.start_method.c_str(),
                r.fit.start_centre.x() * r.field_ut, r.fit.start_centre.y() * r.field_ut,
                r.fit.start_centre.z() * r.field_ut);
  std::printf("%d points from %d rows (%d non-finite, %d overflow rejected)\n", r.points,
              r.samples_used, r.rejected_non_finite, r.rejected_overflow);
  std::printf("\n  constant      value       sigma\n");
  for (int i = 0; i < calibration::kParameterCount; ++i)
    std::printf("  %-8s %10.5f  %10.5f\n", parameter_name(i), k(i), s(i));
  std::printf("\n             delta_min  delta_max    p-p uT     std uT\n");
  std::printf("  before    %9.5f  %9.5f  %9.3f  %9.4f\n", r.before.delta_min, r.before.delta_max,
              r.before.pp_ut, r.before.std_ut);
  std::printf("  after     %9.5f  %9.5f  %9.3f  %9.4f\n", r.after.delta_min, r.after.delta_max,
              r.after.pp_ut, r.after.std_ut);
  std::printf("\nnoise floor %.4f uT (per-axis noise %.4f uT from %s); after/floor = %.2f\n",
              r.noise_floor_ut, r.noise_sigma_ut, r.noise_source.c_str(), r.residual_to_floor);
  if (r.heading_before && r.heading_after)
    std::printf("heading error max: raw %.2f deg, offsets only %.2f deg, calibrated %.3f deg\n",
                r.heading_before->max_deg,
                r.heading_offsets_only ? r.heading_offsets_only->max_deg : 0.0,
                r.heading_after->max_deg);
  print_cross_validation("", "scalar", r.cross_validation);
  if (r.verdict.accepted) {
    std::printf("verdict: ACCEPTED\n");
  } else {
    std::printf("verdict: REJECTED\n");
    for (const std::string& reason : r.verdict.reasons) std::printf("  - %s\n", reason.c_str());
  }
  if (r.vector) {
    const auto& v = *r.vector;
    fmt::print("\nvector method ({}: {} iterations, {}):\n", v.fit.solver, v.fit.iterations,
               v.fit.converged ? "converged" : "NOT converged");
    fmt::print("  rotation {:.4f} deg about [{:.4f}, {:.4f}, {:.4f}], sigma [{:.4f}, {:.4f}, {:.4f}] deg\n",
               v.rotation_angle_deg, v.rotation_axis.x(), v.rotation_axis.y(), v.rotation_axis.z(),
               v.rotation_sigma_deg.x(), v.rotation_sigma_deg.y(), v.rotation_sigma_deg.z());
    fmt::print("  vector error rms {:.4f} uT, max {:.4f} uT (floor {:.4f} uT); heading rms {:.3f} deg, max {:.3f} deg\n",
               v.metrics.rms_ut, v.metrics.max_ut, v.noise_floor_ut, v.metrics.heading_rms_deg,
               v.metrics.heading_max_deg);
    print_cross_validation("  ", "vector", v.cross_validation);
    fmt::print("  verdict: {}\n", v.verdict.accepted ? "ACCEPTED" : "REJECTED");
    for (const std::string& reason : v.verdict.reasons) fmt::print("    - {}\n", reason);
  }
  if (r.ellipsoid) {
    const auto& e = *r.ellipsoid;
    fmt::print("\nellipsoid (Li & Griffiths 2004, comparison only): offset [{:.3f}, {:.3f}, {:.3f}] uT\n",
               e.offset_ut.x(), e.offset_ut.y(), e.offset_ut.z());
    fmt::print("  |B| std {:.4f} uT, p-p {:.3f} uT; vector rms {:.4f} uT; heading max {:.3f} deg\n",
               e.metrics.std_ut, e.metrics.pp_ut, e.metrics.rms_ut, e.metrics.heading_max_deg);
    print_cross_validation("  ", "ellipsoid", e.cross_validation);
  }
  std::printf("wrote %s\n", json_path.c_str());
}

// The verdicts that decide the exit code: the scalar fit's, and the vector fit's when it ran
// (the ellipsoid is a comparison and is never judged).
std::vector<std::string> rejections(const calibration::CalibrationReport& r) {
  std::vector<std::string> out;
  if (!r.verdict.accepted)
    for (const std::string& reason : r.verdict.reasons) out.push_back("scalar: " + reason);
  if (r.vector && !r.vector->verdict.accepted)
    for (const std::string& reason : r.vector->verdict.reasons) out.push_back("vector: " + reason);
  return out;
}

int run_calibrate(const CalibrateArgs& args) {
  use_one_heap_of_huge_pages();
  calibration::CalibrationOptions options = args.options;
  if (args.noise_option && args.noise_option->count() > 0) options.noise_ut = args.noise_ut;
  std::optional<IgrfPlace> igrf;
  if (!args.field_igrf.empty()) {
    if (args.field_ut_option && args.field_ut_option->count() > 0)
      throw InputError("--field-ut and --field-igrf both give the field magnitude; give one: "
                       "--field-ut for a cage's field, --field-igrf for a recording in the Earth's field");
    igrf = field_from_igrf(args.field_igrf);
    options.field_ut = igrf->magnitude_ut;
  }
  calibration::validate(options);  // option errors name the option, not the file

  const std::filesystem::path out_dir(args.out_dir);
  std::error_code ec;
  if (std::filesystem::exists(out_dir, ec) && !std::filesystem::is_directory(out_dir, ec))
    throw InputError("--out " + args.out_dir + " is a file, not a folder; give a folder");

  if (igrf)
    fmt::print("field magnitude {:.3f} uT from IGRF-14 at {:.4f} deg N, {:.4f} deg E, {:.3f} km, {:.3f}\n",
               igrf->magnitude_ut, igrf->latitude_deg, igrf->longitude_deg, igrf->altitude_km,
               igrf->decimal_year);
  const auto samples = runfolder::read_dataset(args.data_path);
  calibration::CalibrationReport result;
  try {
    result = calibration::calibrate(samples, options);
    if (args.method == "vector" || args.method == "all")
      result.vector = calibration::calibrate_vector(samples, options);
    if (args.method == "ellipsoid" || args.method == "all")
      result.ellipsoid = calibration::calibrate_ellipsoid(samples, options);
  } catch (const InputError& e) {
    throw InputError(args.data_path + ": " + e.what());
  }
  result.field_source = igrf ? "igrf" : "option";
  if (igrf)
    result.field_place = calibration::FieldPlace{igrf->latitude_deg, igrf->longitude_deg,
                                                 igrf->altitude_km, igrf->date, igrf->decimal_year};

  std::filesystem::create_directories(out_dir, ec);
  if (ec)
    throw JobError("cannot create the output folder " + args.out_dir + " (" + ec.message() +
                   "); check the path and permissions");
  const std::string json_path = (out_dir / runfolder::CalibrationFile::kFileName).string();
  runfolder::write_calibration_json(json_path, result);
  print_summary(result, json_path);
  const std::vector<std::string> rejected = rejections(result);
  if (!rejected.empty()) {
    std::cerr << "helmcal: the fit was rejected (calibration.json has accepted=false):\n";
    for (const std::string& reason : rejected) std::cerr << "  - " << reason << "\n";
    return kExitFailed;
  }
  return kExitDone;
}

}  // namespace

void add_calibrate_command(CLI::App& app, Runner& runner) {
  auto args = std::make_shared<CalibrateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "calibrate",
      "Fit the paper's 12-constant inverse model to a CSV of sensor readings (uT) taken at one\n"
      "field magnitude over the sphere; writes DIR/calibration.json. Exit 0 accepted, 1 fit\n"
      "rejected (the file is still written, accepted=false), 2 bad input.");
  cmd->add_option("data", args->data_path,
                  "CSV with a header row: x,y,z (sensor reading, uT) required; point (rows of one "
                  "point are averaged), bx,by,bz (applied field, uT, fixture frame: the sensor frame unless the sensor is mounted rotated), overflow "
                  "(0/1) optional; '#' lines are comments")
      ->required();
  args->field_ut_option = cmd->add_option("--field-ut", args->options.field_ut,
                  "magnitude of the applied field in uT; data are divided by it (default 60)")
      ->capture_default_str();
  cmd->add_option("--field-igrf", args->field_igrf,
                  "LAT,LON,ALT_KM,DATE: the field magnitude from IGRF-14 at that place (geodetic "
                  "deg, km above WGS-84) and date (YYYY-MM-DD or decimal year), for a recording "
                  "in the Earth's field; instead of --field-ut");
  cmd->add_option("--solver", args->options.solver,
                  "lm: Levenberg-Marquardt (default; the least-squares optimum in a few iterations); sgd: the paper's "
                  "per-sample gradient descent")
      ->check(CLI::IsMember({"lm", "sgd"}))
      ->capture_default_str();
  cmd->add_option("--method", args->method,
                  "scalar: the paper's |B| fit (default); vector: also b_fixture = R g(raw), the "
                  "rotation against the fixture (needs bx,by,bz: applied field, fixture frame, "
                  "uT); ellipsoid: also the Li & Griffiths ellipsoid fit, for comparison; all: "
                  "the three. Exit 1 when the scalar or the vector fit is rejected")
      ->check(CLI::IsMember({"scalar", "vector", "ellipsoid", "all"}))
      ->capture_default_str();
  cmd->add_option("--learning-rate", args->options.learning_rate,
                  "sgd learning rate alpha, dimensionless (paper: 0.01)")
      ->capture_default_str();
  cmd->add_option("--epochs", args->options.max_epochs,
                  "sgd: most passes over the data before stopping unconverged (default 5000)")
      ->capture_default_str();
  cmd->add_option("--seed", args->options.seed,
                  "seed of the random reordering of the points (default 1)")
      ->capture_default_str();
  cmd->add_option("--max-cubic", args->options.max_cubic,
                  "acceptance: reject when any |C| exceeds this (default 0.05; Table I has 0.008)")
      ->capture_default_str();
  cmd->add_option("--scale-min", args->options.scale_min,
                  "acceptance: reject when any scale B is below this (default 0.5)")
      ->capture_default_str();
  cmd->add_option("--scale-max", args->options.scale_max,
                  "acceptance: reject when any scale B is above this (default 2)")
      ->capture_default_str();
  cmd->add_flag("--huber", args->options.huber,
                "robust Huber weighting (k = 1.345 robust sigma) against outlying points");
  args->noise_option = cmd->add_option("--noise-ut", args->noise_ut,
                  "per-axis sensor noise of one sample, uT, for the noise floor; default: "
                  "estimated from repeats within points, else the datasheet's 0.15");
  cmd->add_option("--out", args->out_dir, "folder for calibration.json (default: current folder)")
      ->capture_default_str();
  cmd->callback([&runner, args] { runner.run = [args] { return run_calibrate(*args); }; });
}

}  // namespace helmcal::app
