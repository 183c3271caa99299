#pragma once
// What the engine lends a step runner, and what the steps hand on to each other.
//
// A runner (step_runners.hpp) takes its step's parameters, the results of earlier steps it needs
// and a StepContext, and returns its result; the engine stores the result and journals the step.
// The context lends the instruments, the run folder, the clock and the log, and the engine's
// control of the coils and the operator (StepControl). So the state machine, the journal and the
// safety stay in one place, the engine, while each step's physics lives in its own file.
#include <spdlog/logger.h>

#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "sequencer/ambient_watch.hpp"
#include "calibration/combine.hpp"
#include "common/clock.hpp"
#include "common/lab_defaults.hpp"
#include "hardware/coil_supply.hpp"
#include "hardware/fixture_control.hpp"
#include "hardware/magnetometer.hpp"
#include "sequencer/procedure.hpp"
#include "sequencer/run_observer.hpp"

namespace helmcal::sequencer {

class Progress;

// A magnetometer under calibration, borrowed, by its name in the lab config.
struct SensorUnderTest {
  std::string name;
  hardware::Magnetometer* device = nullptr;
};

// The instruments, borrowed: the caller owns them (a hardware::Lab) and keeps them alive.
struct EngineLab {
  hardware::CoilSupply* supply = nullptr;
  hardware::Magnetometer* sensor = nullptr;       // the primary sensor (playback, the check)
  hardware::Magnetometer* reference = nullptr;    // needed by earth_field steps
  hardware::FixtureControl* fixture = nullptr;    // non-null: the simulated operator turns it
  Mat3 configured_matrix_ut_per_a = Mat3::Identity() * kDefaultCoilConstantUtPerA;
  double earth_field_max_ut = kDefaultEarthFieldMaxUt;
  // Every sensor a sweep samples, the primary first; empty: `sensor` alone, named "sensor".
  std::vector<SensorUnderTest> sensors;
  // The monitor magnetometer at its own place in the cage (lab config monitor:), or null.
  hardware::Magnetometer* monitor = nullptr;
  Vec3 monitor_position_m = Vec3::Zero();         // coil frame
  // The monitor is the reference itself (lab config `monitor: {use: reference}`; then monitor ==
  // reference): earth_field moves it from the centre to monitor_position_m once E and K are known,
  // and it stays there, so no later step may read it as the centre's field.
  bool monitor_is_reference = false;

  std::vector<SensorUnderTest> all_sensors() const {
    if (!sensors.empty()) return sensors;
    return {{"sensor", sensor}};
  }
};

// The engine's side of a step: the only way a runner changes the outputs, waits, or talks to the
// operator. Every call may throw the engine's abort (Ctrl-C twice, SIGTERM, an unconfirmed
// prompt), which the engine catches, making the coils safe.
class StepControl {
 public:
  virtual ~StepControl() = default;
  // Between points and steps: a pause turns the outputs off and asks resume or abort.
  virtual void safe_point(const std::string& where) = 0;
  // Waits, seeing an abort within 20 ms.
  virtual void sleep(Millis duration) = 0;
  virtual void throw_if_aborted() = 0;
  // Outputs on (once) before a runner sets currents; off with the coils ramped to zero.
  virtual void outputs_on() = 0;
  virtual void outputs_off(const char* why) = 0;
  virtual bool outputs_are_on() const = 0;
  // Outputs off while the operator (or the simulated fixture) turns the satellite.
  virtual void confirm(const std::string& instruction, std::optional<Orientation> orientation) = 0;
  // Outputs off while the operator (or the simulated operator) moves the reference magnetometer
  // to `position_coil_m` (metres from the centre, coil frame): the reference as the monitor.
  virtual void move_reference(const std::string& instruction, const Vec3& position_coil_m) = 0;
  // Tells the live view, if any; never fails the run.
  virtual void notify(const std::function<void(RunObserver&)>& call) = 0;
  // A sweep's point: its rows go to measurements.csv and the journal (fsync'd) before the next
  // point starts; returns once both are on disk.
  virtual void record_point(int step, const std::string& sweep, long point, const std::string& rows_csv) = 0;
  // measurements.csv to disk, at a sweep's end (the rows were appended unsynced: the journal's
  // records carry them until then).
  virtual void sync_measurements() = 0;
  // A sweep's point or a playback update is on disk: the engine counts it (the run's summary)
  // and calls the tests' hook that interrupts mid-step.
  virtual void point_done(int step, long point) = 0;
};

struct StepContext {
  const EngineLab& lab;
  Clock& clock;
  spdlog::logger& log;
  Progress& progress;
  StepControl& control;
  std::string run_dir;
  std::string config_path;
  std::string config_text;
};

// E_hat and the coil matrix K the currents are computed with: from an earth_field step, a cage
// file (`helmcal play --cage`) or, on resume, the journal.
// The monitor's baseline by the earth_field reversals: the ambient change it sees is
// d(t) = m(t) - K_m I(t) - E_m (docs/ambient.md).
struct MonitorBaseline {
  Vec3 earth_field_ut = Vec3::Zero();       // E_m
  Mat3 coil_matrix_ut_per_a = Mat3::Identity();  // K_m
};

struct CoilModel {
  Vec3 earth_field_ut = Vec3::Zero();
  Mat3 matrix_used_ut_per_a = Mat3::Identity();
  std::optional<MonitorBaseline> monitor;   // a lab with a monitor, once earth_field measured it
};

// One sensor's sweeps, by the fixture orientation they were measured in.
using SensorSweeps = std::map<Orientation, calibration::OrientationSweep>;

// What the steps produced so far, in memory (restored from the run folder on resume).
struct CampaignData {
  std::optional<CoilModel> coils;
  std::map<std::string, SensorSweeps> sweeps;  // by sensor name
  // The combined averages, by sensor name: dataset.csv (the primary's) and sensors/NAME/dataset.csv.
  std::map<std::string, std::vector<calibration::CombinedSample>> datasets;
  // Optional sensors that failed: the rest of the campaign goes on without them.
  std::set<std::string> dropped_sensors;
  // With a monitor: every point's ambient change, in the order measured (restored on resume).
  std::vector<AmbientPointRecord> ambient;
};

}  // namespace helmcal::sequencer
