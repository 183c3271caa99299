// `helmcal calibrate DATA.csv`: the offline scalar calibration of one data set.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "app/commands.hpp"
#include "calibration/calibrate.hpp"
#include "calibration/cross_validation.hpp"
#include "calibration/ellipsoid.hpp"
#include "calibration/vector_calibration.hpp"
#include "common/error.hpp"
#include "report/calibration_json.hpp"
#include "report/dataset_csv.hpp"

namespace helmcal::app {

namespace {

struct CalibrateArgs {
  std::string data_path;
  std::string out_dir = ".";
  calibration::CalibrationOptions options;
  std::string method = "scalar";  // scalar | vector | ellipsoid | all
  double noise_ut = 0.0;
  CLI::Option* noise_option = nullptr;  // given or not: without it the noise is estimated
};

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
  calibration::CalibrationOptions options = args.options;
  if (args.noise_option && args.noise_option->count() > 0) options.noise_ut = args.noise_ut;
  calibration::validate(options);  // option errors name the option, not the file

  const std::filesystem::path out_dir(args.out_dir);
  std::error_code ec;
  if (std::filesystem::exists(out_dir, ec) && !std::filesystem::is_directory(out_dir, ec))
    throw InputError("--out " + args.out_dir + " is a file, not a folder; give a folder");

  const auto samples = report::read_dataset_csv(args.data_path);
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

  std::filesystem::create_directories(out_dir, ec);
  if (ec)
    throw JobError("cannot create the output folder " + args.out_dir + " (" + ec.message() +
                   "); check the path and permissions");
  const std::string json_path = (out_dir / "calibration.json").string();
  report::write_calibration_json(json_path, result);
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
  cmd->add_option("--field-ut", args->options.field_ut,
                  "magnitude of the applied field in uT; data are divided by it (default 60)")
      ->capture_default_str();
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
