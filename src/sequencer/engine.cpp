#include "sequencer/engine.hpp"

#include <algorithm>
#include <filesystem>

#include <spdlog/fmt/fmt.h>

#include "common/error.hpp"
#include "common/version.hpp"
#include "hardware/hardware_error.hpp"
#include "common/durable_file.hpp"
#include "runfolder/file_names.hpp"
#include "runfolder/run_file.hpp"
#include "runfolder/json_values.hpp"
#include "sequencer/campaign_log.hpp"
#include "sequencer/measurements_repair.hpp"
#include "sequencer/time_text.hpp"

namespace helmcal::sequencer {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {
// Steps whose effect is in the world or on disk: done once, skipped on resume. combine and
// calibrate are pure computation on the recorded data and simply run again.
bool skipped_when_done(const Step& s) {
  return !std::holds_alternative<CombineStep>(s.body) && !std::holds_alternative<CalibrateStep>(s.body);
}
}  // namespace

JournalSummary check_resumable(const std::string& run_dir, const Procedure& procedure, const std::string& config_text) {
  if (!fs::is_directory(run_dir)) throw InputError("--resume " + run_dir + ": no such run folder");
  JournalSummary j = read_journal((fs::path(run_dir) / runfolder::kJournalFileName).string());
  if (j.procedure_hash && *j.procedure_hash != text_hash(procedure.text)) {
    throw InputError("--resume " + run_dir + ": the procedure " + procedure.source_path +
                     " differs from the one this run started with (" + run_dir +
                     "/procedure.yaml): resume with that procedure, or start a new run");
  }
  if (j.config_hash && *j.config_hash != text_hash(config_text)) {
    throw InputError("--resume " + run_dir + ": the lab config differs from the one this run started with (" +
                     run_dir + "/lab.yaml): resume with that config, or start a new run");
  }
  if (j.outcome && *j.outcome == "done") {
    throw InputError("--resume " + run_dir + ": this run already completed: nothing to resume");
  }
  return j;
}

namespace {
// The sensors this campaign samples: the procedure's, in its order, or every sensor of the lab.
EngineLab with_campaign_sensors(EngineLab lab, const Procedure& procedure) {
  const std::vector<SensorUnderTest> all = lab.all_sensors();
  if (procedure.sensors.empty()) {
    lab.sensors = all;
  } else {
    lab.sensors.clear();
    for (const ProcedureSensor& wanted : procedure.sensors) {
      const auto it = std::find_if(all.begin(), all.end(), [&](const SensorUnderTest& s) { return s.name == wanted.name; });
      if (it == all.end()) throw InputError(wanted.location + ": sensor '" + wanted.name + "' is not a sensor of the lab");
      lab.sensors.push_back(*it);
    }
  }
  lab.sensor = lab.sensors.front().device;
  return lab;
}
}  // namespace

Engine::Engine(const Procedure& procedure, EngineLab lab, EngineOptions options)
    : procedure_(procedure),
      lab_(with_campaign_sensors(lab, procedure)),
      options_(std::move(options)),
      state_([this](RunState from, RunState to, const std::string& reason) {
        if (log_) log_->info("state {} -> {}{}{}", to_string(from), to_string(to), reason.empty() ? "" : ": ", reason);
        if (journal_) {
          try {
            journal_->append(runfolder::StateRecord{std::string(to_string(from)), std::string(to_string(to)), reason,
                                                    iso_utc_now(*options_.clock)});
          } catch (const std::exception& e) {
            if (log_) log_->error("journal: {}", e.what());
          }
        }
        notify([&](RunObserver& o) { o.on_state(std::string(to_string(from)), std::string(to_string(to)), reason); });
      }) {
  if (!lab_.supply || !lab_.sensor) throw std::invalid_argument("Engine needs a supply and a sensor");
  if (!options_.operator_io || !options_.interrupts) throw std::invalid_argument("Engine needs operator io and interrupts");
  if (!options_.clock) throw std::invalid_argument("Engine needs a clock");
  observer_ = options_.observer;
  log_ = options_.log ? options_.log : make_campaign_logger(options_.run_dir, options_.console_log, observer_);
  observer_sink_ = observer_sink_of(*log_);  // detached if the observer is dropped
  progress_ = std::make_unique<Progress>(options_.tty_progress, stderr, log_);
  if (options_.cage) {
    // The state the earth_field step leaves behind, so the steps after it cannot tell the difference.
    data_.coils = CoilModel{options_.cage->earth_field_ut, options_.cage->matrix_used_ut_per_a, std::nullopt};
  }
}

Engine::~Engine() {
  // Last line of defence: whatever happened, the coils end at zero with outputs off.
  outputs_off("engine destroyed");
}

void Engine::drop_observer(const char* why) noexcept {
  observer_ = nullptr;
  if (observer_sink_) observer_sink_->detach();
  try {
    if (log_) log_->warn("run observer dropped ({}): the run goes on without it", why);
  } catch (...) {
  }
}

void Engine::notify(const std::function<void(RunObserver&)>& call) noexcept {
  if (!observer_) return;
  try {
    call(*observer_);
  } catch (const std::exception& e) {
    drop_observer(e.what());
  } catch (...) {
    drop_observer("unknown exception");
  }
}

void Engine::outputs_off(const char* why) noexcept {
  try {
    lab_.supply->deactivate();
    if (outputs_active_ && log_) log_->info("coils ramped to zero, outputs off ({})", why);
  } catch (const std::exception& e) {
    if (log_) log_->error("could not bring the supply to a safe state ({}): {}: switch it off by hand", why, e.what());
  }
  outputs_active_ = false;
}

void Engine::outputs_on() {
  if (outputs_active_) return;
  lab_.supply->activate();
  outputs_active_ = true;
}

void Engine::safe_point(const std::string& where) {
  Interrupts& irq = *options_.interrupts;
  if (irq.abort_requested()) throw Aborted{"aborted by the operator (Ctrl-C twice or SIGTERM) " + where};
  if (!irq.pause_requested()) return;
  state_.to(RunState::pausing, "Ctrl-C " + where);
  outputs_off("pause");
  state_.to(RunState::paused, where);
  notify([&](RunObserver& o) { o.on_prompt("resume", "paused " + where + ": resume or abort?"); });
  const bool resume = options_.operator_io->ask_resume(where);
  notify([](RunObserver& o) { o.on_prompt_answered(); });
  irq.clear_pause();
  if (!resume || irq.abort_requested()) throw Aborted{"aborted by the operator at the pause " + where};
  state_.to(RunState::running, "resumed by the operator");
}

void Engine::throw_if_aborted() {
  if (options_.interrupts->abort_requested()) throw Aborted{"aborted by the operator (Ctrl-C twice or SIGTERM)"};
}

void Engine::sleep(Millis duration) {
  Clock& clock = *options_.clock;
  const auto end = clock.now() + duration;
  for (;;) {
    throw_if_aborted();
    const auto now = clock.now();
    if (now >= end) return;
    // In slices, so that an abort is seen within 20 ms.
    clock.sleep_for(std::min<Clock::Duration>(end - now, Millis(20)));
  }
}

void Engine::confirm(const std::string& instruction, std::optional<Orientation> orientation) {
  outputs_off("operator handles the satellite");
  if (orientation && lab_.fixture) {
    lab_.fixture->set_orientation(*orientation);
    log_->info("simulated operator: satellite {} ({})", hardware::describe(*orientation), instruction);
    options_.operator_io->tell("[simulated operator] " + instruction + " -> done");
    return;
  }
  std::string text = instruction;
  if (orientation) text += " [fixture: satellite " + std::string(hardware::describe(*orientation)) + "]";
  ask_operator(text, instruction);
}

void Engine::move_reference(const std::string& instruction, const Vec3& position_coil_m) {
  outputs_off("operator moves the reference magnetometer");
  if (lab_.fixture) {
    lab_.fixture->place_reference(position_coil_m);
    log_->info("simulated operator: reference at ({:.3f}, {:.3f}, {:.3f}) m ({})", position_coil_m(0),
               position_coil_m(1), position_coil_m(2), instruction);
    options_.operator_io->tell("[simulated operator] " + instruction + " -> done");
    return;
  }
  ask_operator(instruction, instruction);
}

void Engine::ask_operator(const std::string& text, const std::string& instruction) {
  log_->info("prompt: {}", text);
  notify([&](RunObserver& o) { o.on_prompt("confirm", text); });
  const bool confirmed = options_.operator_io->confirm(text);
  notify([](RunObserver& o) { o.on_prompt_answered(); });
  if (!confirmed) throw Aborted{"the operator did not confirm: " + instruction};
  log_->info("operator confirmed");
}

void Engine::record_point(int step, const std::string& sweep, long point, const std::string& rows_csv) {
  // One sync per point: the journal record carries the rows, so an unsynced csv append is
  // enough (resume restores the csv from the journal).
  const std::uint64_t bytes = measurements_->append_point(rows_csv);
  journal_->append(runfolder::PointRecord{step, sweep, point, bytes, rows_csv});
}

void Engine::sync_measurements() { measurements_->sync(); }

void Engine::point_done(int step, long point) {
  ++summary_.points_measured;
  if (options_.after_point) options_.after_point(step, point);
}

void Engine::open_instruments() {
  lab_.supply->configure();
  instruments_.push_back({"supply", lab_.supply->describe(), std::nullopt});
  for (const SensorUnderTest& sensor : lab_.sensors) {
    if (data_.dropped_sensors.count(sensor.name)) continue;
    const std::string sensor_id = sensor.device->open();
    const std::string role = lab_.sensors.size() == 1 ? "sensor" : "sensor " + sensor.name;
    instruments_.push_back({role, sensor.device->describe(), sensor_id});
  }
  if (lab_.reference) {
    const std::string ref_id = lab_.reference->open();
    instruments_.push_back({"reference", lab_.reference->describe(), ref_id});
  }
  if (lab_.monitor && lab_.monitor == lab_.reference) {
    // `use: reference`: the same instrument, its port already open.
    instruments_.push_back({"monitor", "the reference (monitor: use: reference), at its monitoring place after "
                                       "earth_field", instruments_.back().identification});
  } else if (lab_.monitor) {
    const std::string monitor_id = lab_.monitor->open();
    instruments_.push_back({"monitor", lab_.monitor->describe(), monitor_id});
  }
  for (const auto& i : instruments_) {
    log_->info("instrument {}: {}", i.role, i.device + (i.identification ? ", " + *i.identification : ""));
  }
}

void Engine::restore_from_journal() {
  const fs::path dir(options_.run_dir);
  resumed_ = read_journal((dir / runfolder::kJournalFileName).string());
  const std::string csv = (dir / runfolder::MeasurementsFile::kFileName).string();
  // Rows of a point the journal never confirmed go, so that point is measured again exactly
  // once; confirmed rows the csv lost come back from the journal.
  repair_measurements(csv, resumed_);
  std::vector<std::pair<Vec3, Vec3>> commanded;  // per restored ambient record: target (coil frame), set current
  if (fs::exists(csv) && resumed_.csv_bytes > 0) {
    for (const runfolder::MeasurementRow& row : runfolder::read_measurements(csv)) {
      const auto o = hardware::parse_orientation(row.orientation);
      if (!o) throw InputError(csv + ": unknown orientation '" + row.orientation + "'");
      auto& sweep = data_.sweeps[row.sensor][*o];
      sweep.orientation = row.orientation;
      sweep.rotation = hardware::rotation(*o);
      if (sweep.points.empty() || sweep.points.back().point != row.point) {
        sweep.points.push_back({row.point, row.target_sensor_ut, {}});
      }
      if (!row.overflow && !row.invalid) sweep.points.back().readings_ut.push_back(row.field_ut);
      // The primary's rows carry each point's ambient change once per sample: keep one.
      const bool primary = row.sensor == lab_.all_sensors().front().name;
      const bool new_point = data_.ambient.empty() || data_.ambient.back().point != row.point ||
                             data_.ambient.back().orientation != row.orientation;
      if (primary && row.ambient_ut && row.ambient_spread_ut && new_point) {
        data_.ambient.push_back({row.orientation, row.point, *row.ambient_ut, *row.ambient_spread_ut});
        commanded.push_back({row.target_coil_ut, row.set_a});
      }
    }
  }
  for (const auto& [index, rec] : resumed_.step_results) {
    if (!rec.earth_field_ut || !rec.matrix_used_ut_per_a) continue;
    data_.coils = CoilModel{*rec.earth_field_ut, *rec.matrix_used_ut_per_a, std::nullopt};
    if (rec.monitor_earth_field_ut && rec.monitor_matrix_ut_per_a) {
      data_.coils->monitor = MonitorBaseline{*rec.monitor_earth_field_ut, *rec.monitor_matrix_ut_per_a};
    }
  }
  // The d each restored point's set-point cancelled is what its commanded current left of the
  // target: b - E - K I (zero, to the csv's digits, where nothing was cancelled).
  if (data_.coils) {
    for (std::size_t i = 0; i < commanded.size(); ++i) {
      data_.ambient[i].cancelled_ut =
          commanded[i].first - data_.coils->earth_field_ut - data_.coils->matrix_used_ut_per_a * commanded[i].second;
    }
  }
  restore_left_out_sensors();
}

// An optional sensor the interrupted run left out has no rows at points the primary has after it
// failed: it stays out (it may still be unplugged, and the campaign goes on as it had), so the
// resumed run neither opens it nor samples it again.
void Engine::restore_left_out_sensors() {
  const std::string& primary = lab_.sensors.front().name;
  std::set<std::pair<Orientation, long>> primary_points;
  for (const auto& [o, sweep] : data_.sweeps[primary]) {
    for (const auto& p : sweep.points) primary_points.insert({o, p.point});
  }
  for (const SensorUnderTest& sensor : lab_.sensors) {
    if (sensor.name == primary || !optional(sensor.name)) continue;
    std::size_t has = 0;
    for (const auto& [o, sweep] : data_.sweeps[sensor.name]) has += sweep.points.size();
    if (has >= primary_points.size()) continue;
    data_.dropped_sensors.insert(sensor.name);
    log_->warn("sensor {} was left out of this campaign before it was interrupted ({} of the primary's {} points): "
               "it stays out",
               sensor.name, has, primary_points.size());
  }
}

// Only for a campaign of several sensors, or one whose place was given: a one-sensor run at the
// centre has nothing to say here.
void Engine::write_sensors_json() {
  runfolder::SensorsFile file;
  file.coil_geometry = options_.coil_geometry;
  bool placed = false;
  for (const SensorUnderTest& sensor : lab_.sensors) {
    runfolder::SensorEntry e;
    for (const runfolder::SensorEntry& p : options_.sensor_placements) {
      if (p.name == sensor.name) e = p;
    }
    placed = placed || e.position_m.has_value();
    e.name = sensor.name;
    e.device = sensor.device->describe();
    if (data_.dropped_sensors.count(sensor.name)) e.left_out = "left out after it failed (see campaign.log)";
    file.sensors.push_back(e);
  }
  if (lab_.sensors.size() < 2 && !placed) return;
  write_file_atomically((fs::path(options_.run_dir) / runfolder::SensorsFile::kFileName).string(),
                        runfolder::file_text(file));
}

void Engine::write_run_json(bool final_write) {
  runfolder::RunFile run;
  run.procedure = {procedure_.metadata.name, procedure_.source_path, text_hash(procedure_.text)};
  run.config = {options_.config_path, text_hash(options_.config_text)};
  run.metadata = {procedure_.metadata.name, procedure_.metadata.satellite, procedure_.metadata.sensor,
                  procedure_.metadata.operator_name};
  run.instruments = instruments_;
  run.started = started_;
  if (final_write) run.ended = iso_utc_now(*options_.clock);
  run.outcome = final_write ? std::string(to_string(state_.state())) : "running";
  run.reason = state_.reason();
  run.resumed = options_.resume;
  run.simulated = lab_.fixture != nullptr;
  run.software.version = helmcal::version();
  if (lab_.monitor) run.ambient = runfolder::AmbientRef{to_string(procedure_.ambient.mode), procedure_.ambient.threshold_ut};
  write_file_atomically((fs::path(options_.run_dir) / runfolder::RunFile::kFileName).string(),
                                runfolder::file_text(run));
}

RunSummary Engine::run() {
  summary_.run_dir = options_.run_dir;
  started_ = iso_utc_now(*options_.clock);
  const fs::path dir(options_.run_dir);
  try {
    if (options_.resume) restore_from_journal();
    journal_ = std::make_unique<Journal>((dir / runfolder::kJournalFileName).string());
    const std::vector<std::pair<std::string, std::string>> meta{
        {"procedure", procedure_.metadata.name}, {"satellite", procedure_.metadata.satellite},
        {"sensor", procedure_.metadata.sensor},  {"operator", procedure_.metadata.operator_name},
        {"software", std::string("helmcal ") + helmcal::version()}, {"started", started_}};
    measurements_ = std::make_unique<runfolder::MeasurementsFile>((dir / runfolder::MeasurementsFile::kFileName).string(),
                                                                 runfolder::measurements_header(meta));
    journal_->append(runfolder::StartRecord{text_hash(procedure_.text), text_hash(options_.config_text),
                                            options_.resume, started_, measurements_->size()});
    state_.to(RunState::running, options_.resume ? "resuming" : "");
    write_run_json(false);
    open_instruments();
    write_sensors_json();

    long total = 0, done = 0;
    for (std::size_t i = 0; i < procedure_.steps.size(); ++i) {
      if (const auto* s = std::get_if<SweepStep>(&procedure_.steps[i].body)) {
        total += s->points;
        auto it = resumed_.points_done.find(static_cast<int>(i));
        if (it != resumed_.points_done.end()) done += static_cast<long>(it->second.size());
      }
    }
    progress_->begin_campaign(total, done);

    bool first_to_run = true;
    Orientation fixture = Orientation::initial;
    for (std::size_t i = 0; i < procedure_.steps.size(); ++i) {
      const Step& step = procedure_.steps[i];
      const int index = static_cast<int>(i);
      if (skipped_when_done(step) && resumed_.steps_done.count(index)) {
        if (const auto* p = std::get_if<PromptStep>(&step.body); p && p->orientation) fixture = *p->orientation;
        continue;
      }
      if (options_.resume && first_to_run && !std::holds_alternative<PromptStep>(step.body)) {
        confirm("Resuming run " + options_.run_dir + ": make sure the satellite is " +
                    std::string(hardware::describe(fixture)),
                fixture);
        // The reference as the monitor stays where the earth_field step left it.
        if (lab_.monitor_is_reference && data_.coils && data_.coils->monitor) {
          const Vec3& p = lab_.monitor_position_m;
          move_reference(fmt::format("Resuming run {}: make sure the reference magnetometer is at its monitoring "
                                     "place, ({:.3f}, {:.3f}, {:.3f}) m from the coil centre in the coil frame",
                                     options_.run_dir, p(0), p(1), p(2)),
                         p);
        }
      }
      first_to_run = false;
      safe_point("before step " + std::to_string(index + 1) + " (" + step.kind() + ", " + step.location + ")");
      log_->info("step {}/{}: {} ({})", index + 1, procedure_.steps.size(), step.kind(), step.location);
      notify([&](RunObserver& o) {
        StepEvent e{index, static_cast<int>(procedure_.steps.size()), step.kind(), step.kind(), step.location};
        if (const auto* sw = std::get_if<SweepStep>(&step.body)) e.name += " " + std::string(hardware::to_string(sw->orientation));
        o.on_step(e);
      });
      run_step(index, step);
    }
    outputs_off("campaign complete");
    state_.to(RunState::done);
  } catch (const Aborted& a) {
    outputs_off("abort");
    if (state_.state() != RunState::aborting) state_.to(RunState::aborting, a.reason);
    state_.to(RunState::aborted, a.reason);
  } catch (const std::exception& e) {
    outputs_off("failure");
    if (log_) log_->error("{}", e.what());
    if (!is_final(state_.state())) state_.to(RunState::failed, e.what());
  }
  summary_.outcome = state_.state();
  summary_.reason = state_.reason();
  try {
    write_run_json(true);
    write_sensors_json();
    if (journal_) {
      journal_->append(runfolder::EndRecord{std::string(to_string(state_.state())), state_.reason(), iso_utc_now(*options_.clock)});
    }
  } catch (const std::exception& e) {
    if (log_) log_->error("could not record the end of the run: {}", e.what());
  }
  if (log_) log_->flush();
  notify([&](RunObserver& o) { o.on_done(std::string(to_string(state_.state())), state_.reason(), options_.run_dir); });
  return summary_;
}

}  // namespace helmcal::sequencer
