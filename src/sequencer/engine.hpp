#pragma once
// The engine that runs a procedure's steps against a lab, in one run folder.
//
// States change in one place (StateMachine). Every way out — done, a failed step, an abort, an
// exception — ramps the coils to zero and turns the outputs off (CoilSupply::deactivate()) and
// records the outcome in run.json and the journal. Ctrl-C once pauses at the next safe point
// (between points and steps) with the outputs off and asks resume or abort; twice, or SIGTERM,
// aborts. Outputs are off while the operator handles the satellite.
#include <spdlog/logger.h>

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "calibration/calibration_options.hpp"
#include "calibration/earth_field.hpp"
#include "calibration/result.hpp"
#include "common/clock.hpp"
#include "runfolder/cage_file.hpp"
#include "runfolder/sensors_file.hpp"
#include "runfolder/run_file.hpp"
#include "sequencer/campaign_estimate.hpp"
#include "sequencer/interrupts.hpp"
#include "sequencer/journal.hpp"
#include "runfolder/measurements_file.hpp"
#include "sequencer/operator_io.hpp"
#include "sequencer/procedure.hpp"
#include "sequencer/observer_log_sink.hpp"
#include "sequencer/progress.hpp"
#include "sequencer/run_observer.hpp"
#include "sequencer/sweep_timing.hpp"
#include "sequencer/run_state.hpp"
#include "sequencer/step_context.hpp"

namespace helmcal::sequencer {

struct EngineOptions {
  std::string run_dir;           // exists; the engine writes its files there
  bool resume = false;           // continue the run in run_dir from its journal
  std::string config_text;       // the lab config as read (copied as lab.yaml, hashed)
  std::string config_path;
  OperatorIo* operator_io = nullptr;
  Interrupts* interrupts = nullptr;
  // Settle waits, sweep timing and the time stamps in the run folder (tests pass a ManualClock).
  Clock* clock = &real_clock();
  bool tty_progress = false;
  bool console_log = true;       // also log to stderr (tests turn it off)
  // Called after each point is on disk and journaled (tests use it to interrupt mid-sweep).
  std::function<void(int step, long point)> after_point;
  // Told of states, steps, points, prompts, log lines and the end (the live view). Borrowed, may
  // be null; it must never block (run_observer.hpp).
  RunObserver* observer = nullptr;
  // The lab's figures: each sweep's log line then compares its predicted and actual time.
  std::optional<CampaignFigures> campaign_figures;
  // `helmcal play --cage FILE`: E_hat and the K used come from this file, as if an earth_field
  // step had run (docs/playback.md); the playback step then reports the drift since it.
  std::optional<runfolder::CageFile> cage;
  std::string cage_path;
  // The run's logger, shared with the lab's drivers (make_campaign_logger, with this observer).
  // Null: the engine makes its own.
  std::shared_ptr<spdlog::logger> log;
  // What the lab config says of each sensor (type, mounting, position and the coils' departure
  // there), for sensors.json; by name. A sensor not in it gets its name and device only.
  std::vector<runfolder::SensorEntry> sensor_placements;
  std::string coil_geometry;  // described, for sensors.json; empty: none given
};

struct RunSummary {
  RunState outcome = RunState::idle;   // done, failed or aborted
  std::string reason;
  std::string run_dir;
  long points_measured = 0;            // in this invocation
  std::optional<calibration::EarthFieldEstimate> earth_field;
  std::optional<calibration::CalibrationReport> calibration;
  std::optional<double> max_verification_error_ut;
  SweepTiming sweep_timing;            // all sweeps of this invocation
};

// Refuses (InputError, exit 2) to resume run_dir when its journal's hashes differ from this
// procedure and config, or the run already ended done. Touches no hardware.
JournalSummary check_resumable(const std::string& run_dir, const Procedure& procedure,
                               const std::string& config_text);

// Owns the state machine, the journal and the safety; each step's work is its runner's
// (step_runners.hpp), called with a StepContext in which the engine is the StepControl.
class Engine : private StepControl {
 public:
  Engine(const Procedure& procedure, EngineLab lab, EngineOptions options);
  ~Engine() override;
  Engine(const Engine&) = delete;
  Engine& operator=(const Engine&) = delete;

  RunSummary run();

 private:
  struct Aborted {
    std::string reason;
  };

  // StepControl: the runners' only way to the outputs, the operator and the journal (engine.cpp).
  void safe_point(const std::string& where) override;
  void sleep(Millis duration) override;
  void throw_if_aborted() override;
  void outputs_on() override;
  void outputs_off(const char* why) noexcept override;
  bool outputs_are_on() const override { return outputs_active_; }
  void confirm(const std::string& instruction, std::optional<Orientation> orientation) override;
  void move_reference(const std::string& instruction, const Vec3& position_coil_m) override;
  // One observer that throws is dropped (logged once), never fails the run.
  void notify(const std::function<void(RunObserver&)>& call) noexcept override;
  void record_point(int step, const std::string& sweep, long point, const std::string& rows_csv) override;
  void sync_measurements() override;
  void point_done(int step, long point) override;

  // The run (engine.cpp).
  // A prompt the operator confirms (Enter) or refuses (the run aborts, naming `instruction`).
  void ask_operator(const std::string& text, const std::string& instruction);
  void open_instruments();
  void restore_from_journal();
  void restore_left_out_sensors();
  void write_run_json(bool final_write);
  void write_sensors_json();
  void drop_observer(const char* why) noexcept;

  // The steps (steps.cpp): run_step visits the step's type, one run_body per type calls its
  // runner and keeps what it returned in data_; `done` is the step's journal record.
  StepContext context();
  void run_step(int index, const Step& step);
  void run_body(int index, const CheckStep& s, runfolder::StepDoneRecord& done);
  void run_body(int index, const EarthFieldStep& s, runfolder::StepDoneRecord& done);
  void run_body(int index, const PromptStep& s, runfolder::StepDoneRecord& done);
  void run_body(int index, const SweepStep& s, runfolder::StepDoneRecord& done);
  void run_body(int index, const SelfTestStep& s, runfolder::StepDoneRecord& done);
  void run_body(int index, const CombineStep& s, runfolder::StepDoneRecord& done);
  void run_body(int index, const CalibrateStep& s, runfolder::StepDoneRecord& done);
  void run_body(int index, const ZeroStep& s, runfolder::StepDoneRecord& done);
  void run_body(int index, const WaitStep& s, runfolder::StepDoneRecord& done);
  void run_body(int index, const PlaybackStep& s, runfolder::StepDoneRecord& done);
  const CoilModel& coils_for(const char* step) const;
  bool optional(const std::string& sensor) const;
  bool skipped_optional(const std::string& sensor, const std::string& label);
  // A watched campaign with points taken while the ambient field moved: the verdict says so.
  void reject_if_ambient_moved(calibration::CalibrationReport& report) const;

  const Procedure& procedure_;
  EngineLab lab_;
  EngineLab active_lab_;  // lab_ without the sensors left out: what context() lends the runners
  EngineOptions options_;
  RunObserver* observer_ = nullptr;
  std::shared_ptr<ObserverLogSink> observer_sink_;
  std::shared_ptr<spdlog::logger> log_;
  std::unique_ptr<Journal> journal_;
  std::unique_ptr<runfolder::MeasurementsFile> measurements_;
  std::unique_ptr<Progress> progress_;
  StateMachine state_;
  JournalSummary resumed_;              // empty unless resuming
  bool outputs_active_ = false;
  std::string started_;
  std::vector<runfolder::Instrument> instruments_;
  RunSummary summary_;
  CampaignData data_;                   // what the steps produced (restored from disk on resume)
};

}  // namespace helmcal::sequencer
