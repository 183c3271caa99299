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
#include "calibration/combine.hpp"
#include "calibration/earth_field.hpp"
#include "calibration/result.hpp"
#include "common/lab_defaults.hpp"
#include "common/clock.hpp"
#include "hardware/coil_supply.hpp"
#include "hardware/fixture_control.hpp"
#include "hardware/magnetometer.hpp"
#include "runfolder/cage_file.hpp"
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

namespace helmcal::sequencer {

// The instruments, borrowed: the caller owns them (a hardware::Lab) and keeps them alive.
struct EngineLab {
  hardware::CoilSupply* supply = nullptr;
  hardware::Magnetometer* sensor = nullptr;
  hardware::Magnetometer* reference = nullptr;    // needed by earth_field steps
  hardware::FixtureControl* fixture = nullptr;    // non-null: the simulated operator turns it
  Mat3 configured_matrix_ut_per_a = Mat3::Identity() * kDefaultCoilConstantUtPerA;
  double earth_field_max_ut = kDefaultEarthFieldMaxUt;
};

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

class Engine {
 public:
  Engine(const Procedure& procedure, EngineLab lab, EngineOptions options);
  ~Engine();
  Engine(const Engine&) = delete;
  Engine& operator=(const Engine&) = delete;

  RunSummary run();

 private:
  struct Aborted {
    std::string reason;
  };

  // Control and safety (engine.cpp).
  void open_instruments();
  void make_safe(const char* why) noexcept;
  void ensure_active();
  void safe_point(const std::string& where);
  void sleep_interruptible(Millis duration);
  void confirm(const std::string& instruction, std::optional<Orientation> orientation);
  void restore_from_journal();
  void write_run_json(bool final_write);

  // Calls the observer, if any; one that throws is dropped (logged once), never fails the run.
  template <class F>
  void notify(F&& call) noexcept {
    if (!observer_) return;
    try {
      call(*observer_);
    } catch (const std::exception& e) {
      drop_observer(e.what());
    } catch (...) {
      drop_observer("unknown exception");
    }
  }
  void drop_observer(const char* why) noexcept;

  // Steps: run_step visits the step's type; one run_body per type (steps.cpp), which may call
  // a step_* of its own file. `done` is the step's journal record, for what it produced.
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
  void step_check();
  void step_earth_field(int index, const EarthFieldStep& s);
  void step_prompt(const PromptStep& s);
  void step_sweep(int index, const SweepStep& s);
  void step_self_test(const SelfTestStep& s);
  void step_combine(int index, const CombineStep& s);
  void step_calibrate(int index, const CalibrateStep& s);
  void add_vector_method(calibration::CalibrationReport& rep, const calibration::CalibrationOptions& opts);
  void step_playback(int index, const PlaybackStep& s);  // step_playback.cpp

  // Helpers for sampling.
  struct Averaged {
    Vec3 mean_ut = Vec3::Zero();
    Vec3 sem_ut = Vec3::Zero();
    int used = 0;
  };
  Averaged read_reference(int samples, Millis settle);
  PointEvent point_event(int index, const std::string& sweep, const calibration::PointSamples& point,
                         const Vec3& set_a, const Vec3& readback_a, double sensor_rate_hz) const;
  std::string measurements_path() const;
  std::optional<CalibrateStep> calibrate_options_after(int index) const;

  const Procedure& procedure_;
  EngineLab lab_;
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

  // What the steps produced, in memory (restored from disk on resume).
  Vec3 earth_field_ut_ = Vec3::Zero();
  Mat3 matrix_used_ut_per_a_ = Mat3::Identity();
  bool have_earth_field_ = false;
  std::map<Orientation, calibration::OrientationSweep> sweeps_;
  std::vector<calibration::CombinedSample> dataset_;
  bool have_dataset_ = false;
};

}  // namespace helmcal::sequencer
