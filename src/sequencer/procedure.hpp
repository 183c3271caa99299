#pragma once
// A campaign procedure (procedures/*.yaml) as typed steps. docs/procedures.md is the reference of
// every step and key. Loading checks syntax, keys, types and order; check_physics() checks the
// currents against a lab. Both run before any hardware is touched.
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "sequencer/ambient_watch.hpp"
#include "common/lab_defaults.hpp"
#include "sequencer/supply_figures.hpp"
#include "hardware/orientation.hpp"
#include "hardware/units.hpp"

namespace helmcal::sequencer {

// What a step's parser reads (step_parsers.cpp): its keys, where it is, for messages.
struct StepInput;

using hardware::Mat3;
using hardware::Orientation;
using hardware::Vec3;
using Millis = std::chrono::milliseconds;

struct Metadata {
  std::string name;        // required: names the run folder
  std::string satellite;
  std::string sensor;
  std::string operator_name;
};

// Each step is a struct with its name in procedures (kName) and its parser (step_parsers.cpp);
// StepBody lists them, step_registry.hpp makes the name table from that list, and the engine
// has one runner per struct (Engine::run_body, steps.cpp). Adding a step: its struct here, its
// parser, its runner, its section in docs/procedures.md; a missing parser or runner does not
// compile.

// Every instrument answers (configure + identification + one sample each).
struct CheckStep {
  static constexpr std::string_view kName = "check";
  static CheckStep parse(const StepInput& in);
};

// Reversed-current estimate of E and K, then a verification of the compensation.
struct EarthFieldStep {
  static constexpr std::string_view kName = "earth_field";
  static EarthFieldStep parse(const StepInput& in);
  double current_a = 0.5;             // |I| of each reversal
  int samples = 8;                    // reference samples per state
  Millis settle{200};
  std::vector<Vec3> verify_ut{Vec3::Zero(), Vec3(30, 0, 0), Vec3(0, 30, 0), Vec3(0, 0, 30)};
  double max_error_ut = 0.5;          // verification passes when every |error| is below
  double matrix_tolerance = 0.05;     // estimated vs configured K, relative to the diagonal
  double max_cross_coupling = 0.10;
  bool use_estimated_matrix = true;   // sweeps use the estimated K (else the configured one)
  bool fail_on_check = true;          // a failed check stops the run (else it is recorded)
};

// Asks the operator for something; names the orientation when the fixture has to turn.
struct PromptStep {
  static constexpr std::string_view kName = "prompt";
  static PromptStep parse(const StepInput& in);
  std::string message;
  std::optional<Orientation> orientation;
};

enum class PointDistribution { equal_area, uniform_random };

struct SweepStep {
  static constexpr std::string_view kName = "sweep";
  static SweepStep parse(const StepInput& in);
  Orientation orientation = Orientation::initial;
  int points = 200;
  double field_ut = 60.0;
  int samples = 4;
  Millis settle{100};
  PointDistribution distribution = PointDistribution::equal_area;
  std::uint64_t seed = 1;             // for uniform_random
  Millis sample_timeout{2000};
  bool nearest_neighbour_order = true;  // order: nearest_neighbour (default) or index
};

struct SelfTestStep {
  static constexpr std::string_view kName = "self_test";
  static SelfTestStep parse(const StepInput& in);
  bool required = true;               // a failed self test fails the run
};

enum class CombineMethod { three_orientation_average, four_orientation_average };

struct CombineStep {
  static constexpr std::string_view kName = "combine";
  static CombineStep parse(const StepInput& in);
  CombineMethod use = CombineMethod::three_orientation_average;  // which becomes dataset.csv
  bool joint_fit = true;
};

struct CalibrateStep {
  static constexpr std::string_view kName = "calibrate";
  static CalibrateStep parse(const StepInput& in);
  std::string solver = "lm";
  double learning_rate = 0.01;
  int max_epochs = 5000;
  int max_iterations = 100;
  std::uint64_t seed = 1;
  bool huber = false;
  double huber_k = 1.345;
  std::optional<double> noise_ut;
  std::string method = "scalar";  // scalar | vector | all (calibrate --method)
  double max_cubic = 0.05;         // acceptance bounds (calibration/acceptance.hpp)
  double scale_min = 0.5;
  double scale_max = 2.0;
};

struct ZeroStep {
  static constexpr std::string_view kName = "zero";
  static ZeroStep parse(const StepInput& in);
};

struct WaitStep {
  static constexpr std::string_view kName = "wait";
  static WaitStep parse(const StepInput& in);
  Millis duration{0};
  std::string reason;
};

// Plays a field profile (docs/playback.md) through the coils on its timestamps, recording the
// reference and the sensor all along.
struct PlaybackStep {
  static constexpr std::string_view kName = "playback";
  static PlaybackStep parse(const StepInput& in);
  std::string profile;                 // the CSV, resolved against the procedure file's folder
  Orientation orientation = Orientation::initial;  // the fixture's; must match the last prompt
  double speed = 1.0;                  // profile seconds per wall-clock second
  int loop = 1;                        // times the profile is played
  int ambient_samples = 8;             // reference samples of the ambient field, coils off
  double max_age_h = 8.0;              // with --cage: an older cage file is used with a warning
  std::string calibration;             // a calibration.json to check in the loop (empty: none), resolved as profile
  Millis sample_timeout{2000};
};

using StepBody = std::variant<CheckStep, EarthFieldStep, PromptStep, SweepStep, SelfTestStep, CombineStep,
                              CalibrateStep, ZeroStep, WaitStep, PlaybackStep>;

struct Step {
  std::string location;  // "procedures/x.yaml:12:5", for messages
  StepBody body;
  std::string kind() const;  // its name in procedures: "sweep", ...
};

// A sensor the procedure calibrates (`sensors: {NAME: {optional: true}}`). An optional sensor
// that fails mid-campaign is left out of the rest of it, its points so far kept; any other
// sensor's failure stops the campaign.
struct ProcedureSensor {
  std::string name;
  bool optional = false;
  std::string location;  // file:line:column, for messages
};

struct Procedure {
  std::string source_path;
  std::string text;      // the file as read: copied into the run folder and hashed
  Metadata metadata;
  // Empty: every sensor of the lab, none optional. The first is the primary (calibration.json).
  std::vector<ProcedureSensor> sensors;
  std::vector<Step> steps;
  // What the campaign does with its monitor's ambient change (docs/ambient.md). Watch by
  // default: without a monitor there is nothing to watch.
  AmbientPolicy ambient{AmbientPolicy::Mode::watch};
  std::string ambient_location;  // "file:line:col" of an `ambient:` key, empty when absent
};

// Throws InputError "file:line:column: what, and what to do".
Procedure load_procedure(const std::string& path);
// earth_field_given: the engine is seeded with an Earth-field estimate (EngineOptions::cage,
// `helmcal play --cage`), so sweeps and playbacks need no earth_field step before them.
Procedure parse_procedure(const std::string& text, const std::string& source_path, bool earth_field_given = false);

// What the physics check needs to know of the lab.
struct LabLimits {
  Mat3 matrix_ut_per_a = Mat3::Identity() * kDefaultCoilConstantUtPerA;  // configured K
  double earth_field_max_ut = kDefaultEarthFieldMaxUt;
  double max_current_a = 0.0;
  double max_slew_a_per_s = 0.0;                    // 0: not checked
  // Where the driver's requests go and at what pace, for a playback's schedule
  // (playback_pace.hpp); none: not checked.
  std::optional<SupplyFigures> supply;
  double reference_rate_hz = 20.0;                  // the engine waits for a reading per update
  std::string config_path;                          // for messages
  std::vector<std::string> sensor_names{"sensor"};  // the lab's sensors: those a procedure may name
  bool has_monitor = false;                         // the lab config has a monitor: section
  // Its monitor is the reference (monitor: use: reference): the first earth_field step leaves the
  // reference at the monitor's place, so no step after it may read the reference as the centre's.
  bool monitor_is_reference = false;
};

// Every current any step can command must be within max_current_a (and a playback's current steps
// within the slew limit) with the configured K and any
// ambient field up to earth_field_max_ut; every sensor the procedure names is one of the lab's; on a
// lab whose monitor is the reference, no earth_field or playback step after the first earth_field.
// Throws InputError naming the step's file:line:column.
void check_physics(const Procedure& procedure, const LabLimits& limits);

std::string_view to_string(CombineMethod m);
std::string_view to_string(PointDistribution d);

}  // namespace helmcal::sequencer
