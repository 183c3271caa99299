// The step loop's glue: one run_body per step type calls its runner (step_runners.hpp,
// combine_sweeps.hpp, calibrate_dataset.hpp), keeps its result in data_ and the run's summary,
// and writes the files of the pure computations. prompt, zero and wait are the engine's own moves.
#include <algorithm>
#include <filesystem>

#include "common/durable_file.hpp"
#include "common/error.hpp"
#include "runfolder/calibration_file.hpp"
#include "runfolder/combine_file.hpp"
#include "runfolder/dataset_file.hpp"
#include "sequencer/calibrate_dataset.hpp"
#include "sequencer/calibrate_options.hpp"
#include "sequencer/combine_sweeps.hpp"
#include "sequencer/engine.hpp"
#include "sequencer/sensor_alignment.hpp"
#include "sequencer/sensor_files.hpp"
#include "sequencer/step_runners.hpp"
#include "sequencer/time_text.hpp"

namespace helmcal::sequencer {

namespace fs = std::filesystem;

namespace {
void write_dataset_file(const std::string& run_dir, const std::vector<SensorUnderTest>& sensors,
                        const std::string& sensor, const std::vector<calibration::CombinedSample>& dataset) {
  write_sensor_file(run_dir, sensors, sensor, runfolder::DatasetFile::kFileName,
                    runfolder::dataset_text(calibration::to_samples(dataset)));
}

// "combine" in a one-sensor run, "combine (boom)" in a campaign of several: the log's prefix.
std::string step_label(const char* step, const std::vector<SensorUnderTest>& sensors, const std::string& sensor) {
  return sensors.size() > 1 ? std::string(step) + " (" + sensor + ")" : std::string(step);
}
}  // namespace

StepContext Engine::context() {
  // The runners see the sensors still in the campaign: an optional one left out is not checked,
  // self-tested or sampled again.
  active_lab_ = lab_;
  std::erase_if(active_lab_.sensors, [&](const SensorUnderTest& s) { return data_.dropped_sensors.count(s.name) > 0; });
  return StepContext{active_lab_, *options_.clock, *log_, *progress_, *this,
                     options_.run_dir, options_.config_path, options_.config_text};
}

void Engine::run_step(int index, const Step& step) {
  runfolder::StepDoneRecord done{index, std::string(step.kind()), "", {}, {}, {}, {}};
  // One run_body per step type: a step without one does not compile.
  std::visit([&](const auto& body) { run_body(index, body, done); }, step.body);
  done.time = iso_utc_now(*options_.clock);
  journal_->append(done);
}

const CoilModel& Engine::coils_for(const char* step) const {
  if (!data_.coils) throw JobError(std::string(step) + ": no Earth-field estimate (the earth_field step did not run)");
  return *data_.coils;
}

void Engine::run_body(int, const CheckStep&, runfolder::StepDoneRecord&) {
  StepContext ctx = context();
  run_check(ctx);
}

void Engine::run_body(int, const EarthFieldStep& s, runfolder::StepDoneRecord& done) {
  StepContext ctx = context();
  const EarthFieldOutcome out = run_earth_field(s, ctx);
  data_.coils = out.coils;
  summary_.earth_field = out.estimate;
  summary_.max_verification_error_ut = out.max_verification_error_ut;
  done.earth_field_ut = out.coils.earth_field_ut;
  done.matrix_used_ut_per_a = out.coils.matrix_used_ut_per_a;
  if (out.coils.monitor) {
    done.monitor_earth_field_ut = out.coils.monitor->earth_field_ut;
    done.monitor_matrix_ut_per_a = out.coils.monitor->coil_matrix_ut_per_a;
  }
  enforce_earth_field_checks(s, out, *log_);
}

void Engine::run_body(int, const PromptStep& s, runfolder::StepDoneRecord&) { confirm(s.message, s.orientation); }

void Engine::run_body(int index, const SweepStep& s, runfolder::StepDoneRecord&) {
  SweepInputs in{.coils = coils_for("sweep"), .sweeps = {}, .done = {}, .figures = options_.campaign_figures,
                 .sensors = {}, .optional_sensors = {}, .ambient = procedure_.ambient};
  for (const SensorUnderTest& sensor : lab_.sensors) {
    if (data_.dropped_sensors.count(sensor.name)) continue;
    in.sensors.push_back(sensor);
    const auto& by_orientation = data_.sweeps[sensor.name];
    if (auto it = by_orientation.find(s.orientation); it != by_orientation.end()) in.sweeps[sensor.name] = it->second;
  }
  for (const ProcedureSensor& p : procedure_.sensors) {
    if (p.optional) in.optional_sensors.insert(p.name);
  }
  if (auto it = resumed_.points_done.find(index); it != resumed_.points_done.end()) in.done = it->second;
  StepContext ctx = context();
  SweepOutcome out = run_sweep(index, s, std::move(in), ctx);
  for (auto& [sensor, sweep] : out.sweeps) data_.sweeps[sensor][s.orientation] = std::move(sweep);
  for (const std::string& sensor : out.dropped) data_.dropped_sensors.insert(sensor);
  data_.ambient.insert(data_.ambient.end(), out.ambient.begin(), out.ambient.end());
  summary_.sweep_timing += out.timing;
}

void Engine::run_body(int, const SelfTestStep& s, runfolder::StepDoneRecord&) {
  StepContext ctx = context();
  run_self_test(s, ctx);
}

bool Engine::optional(const std::string& sensor) const {
  return std::any_of(procedure_.sensors.begin(), procedure_.sensors.end(),
                     [&](const ProcedureSensor& p) { return p.name == sensor && p.optional; });
}

// An optional sensor left out mid-campaign, whose points do not make what a step needs (every
// orientation's sweep, say): the step goes on for the others, and the log says so.
bool Engine::skipped_optional(const std::string& sensor, const std::string& label) {
  if (!data_.dropped_sensors.count(sensor) || !data_.sweeps[sensor].empty()) return false;
  log_->warn("{}: skipped, the optional sensor was left out before it had a point", label);
  return true;
}

void Engine::run_body(int index, const CombineStep& s, runfolder::StepDoneRecord&) {
  const calibration::CalibrationOptions opts =
      calibration_options(calibrate_step_after(procedure_, index), sweep_field_ut(procedure_));
  for (const SensorUnderTest& sensor : lab_.sensors) {
    const std::string label = step_label("combine", lab_.sensors, sensor.name);
    if (skipped_optional(sensor.name, label)) continue;
    CombineOutcome out;
    try {
      out = combine_sweeps(s, data_.sweeps[sensor.name], opts);
    } catch (const std::exception& e) {
      if (!optional(sensor.name)) throw;
      log_->warn("{}: {}; the sensor is optional: it has no calibration in this run", label, e.what());
      data_.dropped_sensors.insert(sensor.name);
      continue;
    }
    if (out.file.residual_field_source == "joint_fit" && out.file.residual_field_ut) {
      const Vec3& e = *out.file.residual_field_ut;
      log_->info("{}: joint fit residual field ({:.3f}, {:.3f}, {:.3f}) uT", label, e(0), e(1), e(2));
    }
    write_sensor_file(options_.run_dir, lab_.sensors, sensor.name, runfolder::CombineFile::kFileName,
                      runfolder::file_text(out.file));
    write_dataset_file(options_.run_dir, lab_.sensors, sensor.name, out.dataset);
    log_->info("{}: {} samples in dataset.csv ({})", label, out.dataset.size(), to_string(s.use));
    data_.datasets[sensor.name] = std::move(out.dataset);
  }
}

void Engine::reject_if_ambient_moved(calibration::CalibrationReport& report) const {
  if (procedure_.ambient.mode == AmbientPolicy::Mode::off || data_.ambient.empty()) return;
  const double threshold_ut = procedure_.ambient.threshold_ut;
  const std::string reason = ambient_reason(summarize_ambient(data_.ambient, threshold_ut), threshold_ut,
                                            procedure_.ambient.mode == AmbientPolicy::Mode::cancel);
  if (reason.empty()) return;
  report.verdict.accepted = false;
  report.verdict.reasons.push_back(reason);
  if (report.vector) {
    report.vector->verdict.accepted = false;
    report.vector->verdict.reasons.push_back(reason);
  }
}

void Engine::run_body(int index, const CalibrateStep& s, runfolder::StepDoneRecord&) {
  std::vector<std::pair<std::string, calibration::CalibrationReport>> reports;
  for (const SensorUnderTest& sensor : lab_.sensors) {
    const std::string label = step_label("calibrate", lab_.sensors, sensor.name);
    if (skipped_optional(sensor.name, label)) continue;
    const SensorSweeps& sweeps = data_.sweeps[sensor.name];
    CalibrateOutcome out;
    try {
      if (!data_.datasets.count(sensor.name)) {
        auto dataset = last_sweep_dataset(procedure_, index, sweeps);
        if (!dataset) throw JobError(label + ": no sweep data");
        write_dataset_file(options_.run_dir, lab_.sensors, sensor.name, *dataset);
        data_.datasets[sensor.name] = std::move(*dataset);
      }
      out = calibrate_dataset(s, data_.datasets[sensor.name], sweeps, calibration_options(s, sweep_field_ut(procedure_)));
    } catch (const std::exception& e) {
      if (!optional(sensor.name)) throw;
      log_->warn("{}: {}; the sensor is optional: it has no calibration in this run", label, e.what());
      data_.dropped_sensors.insert(sensor.name);
      continue;
    }
    reject_if_ambient_moved(out.report);
    const calibration::CalibrationReport& rep = out.report;
    if (rep.vector) {
      const auto& v = *rep.vector;
      log_->info("{} (vector): rotation {:.3f} deg, rms {:.3f} uT, heading max {:.3f} deg; verdict {}", label,
                 v.rotation_angle_deg, v.metrics.rms_ut, v.metrics.heading_max_deg,
                 v.verdict.accepted ? "accepted" : "REJECTED");
      for (const auto& r : v.verdict.reasons) log_->warn("{} (vector): {}", label, r);
    }
    for (const std::string& note : out.notes) log_->warn("{}", note);
    write_sensor_file(options_.run_dir, lab_.sensors, sensor.name, runfolder::CalibrationFile::kFileName,
                      runfolder::calibration_json_text(rep));
    if (sensor.name == lab_.sensors.front().name) summary_.calibration = rep;
    log_->info("{} ({}): before p-p {:.3f} uT std {:.3f} uT; after p-p {:.3f} uT std {:.3f} uT; noise floor "
               "{:.3f} uT; verdict {}",
               label, rep.fit.solver, rep.before.pp_ut, rep.before.std_ut, rep.after.pp_ut, rep.after.std_ut,
               rep.noise_floor_ut, rep.verdict.accepted ? "accepted" : "REJECTED");
    for (const auto& r : rep.verdict.reasons) log_->warn("{}: {}", label, r);
    reports.emplace_back(sensor.name, rep);
  }
  if (const auto alignment = align_sensors(reports, data_.sweeps)) {
    runfolder::write_alignment_file((fs::path(options_.run_dir) / runfolder::AlignmentFile::kFileName).string(),
                                    *alignment);
    for (const runfolder::AlignmentPairRecord& p : alignment->pairs) {
      log_->info("alignment {} against {}: {:.3f} deg (1-sigma {:.3f}, {:.3f}, {:.3f} deg); corrected fields differ "
                 "by {:.3f} uT rms, {:.3f} uT at most",
                 p.sensor_b, p.sensor_a, p.angle_deg, p.sigma_deg(0), p.sigma_deg(1), p.sigma_deg(2),
                 p.residual_rms_ut, p.residual_max_ut);
    }
  }
}

void Engine::run_body(int, const ZeroStep&, runfolder::StepDoneRecord&) {
  outputs_on();
  lab_.supply->set_currents(Vec3::Zero());
  log_->info("coils at zero (outputs on)");
}

void Engine::run_body(int, const WaitStep& s, runfolder::StepDoneRecord&) {
  log_->info("waiting {} ms{}{}", s.duration.count(), s.reason.empty() ? "" : ": ", s.reason);
  sleep(s.duration);
}

void Engine::run_body(int index, const PlaybackStep& s, runfolder::StepDoneRecord&) {
  const PlaybackInputs in{.coils = coils_for("playback"),
                          .cage = options_.cage ? &*options_.cage : nullptr,
                          .cage_path = options_.cage_path,
                          .figures = options_.campaign_figures,
                          .ambient = procedure_.ambient};
  StepContext ctx = context();
  run_playback(index, s, in, ctx);
}

}  // namespace helmcal::sequencer
