#pragma once
// The step runners: one per step kind that does more than the engine's own moves (prompt, zero
// and wait are the engine's: steps.cpp). Each takes its step, the earlier results it needs and
// the context, and returns what it produced; the engine keeps the results (CampaignData) and the
// journal. Runners that touch the lab get a StepContext; combine and calibrate are plain
// computation on the recorded data and get none (combine_sweeps.hpp, calibrate_dataset.hpp).
#include <map>
#include <optional>
#include <set>
#include <string>

#include "sequencer/ambient_watch.hpp"
#include "calibration/combine.hpp"
#include "calibration/earth_field.hpp"
#include "runfolder/cage_file.hpp"
#include "sequencer/campaign_estimate.hpp"
#include "sequencer/procedure.hpp"
#include "sequencer/step_context.hpp"
#include "sequencer/sweep_timing.hpp"

namespace helmcal::sequencer {

// check: the supply answers with no faults, each magnetometer sends a sample.
void run_check(StepContext& ctx);

// self_test: the sensor's bias self test with the coils at zero; writes self_test.json and
// throws when it fails and the step requires it.
void run_self_test(const SelfTestStep& step, StepContext& ctx);

// earth_field: the reversed-current estimate of E_hat and K with the reference at the centre,
// its checks and a verification with test vectors; writes earth_field.json and cage.json.
struct EarthFieldOutcome {
  calibration::EarthFieldEstimate estimate;
  CoilModel coils;                  // what the sweeps and the playback compute currents with
  double max_verification_error_ut = 0.0;
  std::vector<calibration::Check> checks;
};
EarthFieldOutcome run_earth_field(const EarthFieldStep& step, StepContext& ctx);
// A failed check fails the step (on_check_failure: fail) or is logged (warn). Apart from the
// runner, so that the run's summary has the estimate of a step that failed its checks.
void enforce_earth_field_checks(const EarthFieldStep& step, const EarthFieldOutcome& outcome, spdlog::logger& log);

// sweep: the step's points over the sphere in one fixture orientation, each recorded through
// StepControl::record_point before the next. `sweep` holds the points a resumed run already has
// (`done` their numbers); the outcome's sweep has them and the new ones, in point order.
// Every sensor is sampled at each point in the same settled window, each at its own rate; a
// point's rows of all sensors are one journal record, so a resumed run has every point of every
// sensor exactly once.
struct SweepOutcome {
  std::map<std::string, calibration::OrientationSweep> sweeps;  // by sensor name
  std::vector<std::string> dropped;  // optional sensors that failed in this sweep (left out after)
  SweepTiming timing;
  std::vector<AmbientPointRecord> ambient;  // with a monitor: each point's ambient change
};
struct SweepInputs {
  const CoilModel& coils;
  std::map<std::string, calibration::OrientationSweep> sweeps;  // resumed points, by sensor name
  std::set<long> done;
  std::optional<CampaignFigures> figures;  // for the predicted-against-actual log line
  std::vector<SensorUnderTest> sensors;    // those to sample, the primary first
  std::set<std::string> optional_sensors;  // may be left out when they fail
  AmbientPolicy ambient;                   // flags the points taken while the field moved
};
SweepOutcome run_sweep(int index, const SweepStep& step, SweepInputs in, StepContext& ctx);

// playback: a field profile through the coils on its timestamps; writes playback.csv,
// playback_samples.csv and playback.json.
struct PlaybackInputs {
  const CoilModel& coils;
  const runfolder::CageFile* cage = nullptr;  // `helmcal play --cage`: its drift is reported
  std::string cage_path;
  std::optional<CampaignFigures> figures;     // the pace check against the driver's requests
  AmbientPolicy ambient;                      // cancel: every update takes the monitor's d out
};
void run_playback(int index, const PlaybackStep& step, const PlaybackInputs& in, StepContext& ctx);

}  // namespace helmcal::sequencer
