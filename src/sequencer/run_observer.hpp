#pragma once
// What the engine tells whoever watches a run (the live view, a test): state changes, steps,
// points, instrument readings, prompts, log lines and the end. Every call is made on the
// sequencer's thread at the moment the fact is true on disk (a point after its journal record is
// synced), so an observer must copy what it needs and return at once: it never blocks, waits or
// throws (a throw is caught and logged once, then the observer is dropped). A slow consumer loses
// events, the run never loses a point (src/live queues with a bound and drops).
//
// The events are generic on purpose: a new step kind needs no new event, it gets on_step with its
// kind and location; only a new kind of fact (not a new step) adds a method here.
#include <string>
#include <vector>

#include "hardware/units.hpp"

namespace helmcal::sequencer {

struct StepEvent {
  int index = 0;              // 0-based
  int steps = 0;              // steps in the procedure
  std::string kind;           // the step's registry name ("sweep", "prompt", ...)
  std::string name;           // "sweep z180", or the kind
  std::string location;       // procedure file:line:column
};

struct PointEvent {
  int step = 0;
  std::string sweep;          // orientation name
  long point = 0;             // index on the sphere
  long sweep_done = 0, sweep_total = 0;
  long points_done = 0, points_total = 0;   // the campaign's, resumed points included
  double sweep_eta_s = 0.0, campaign_eta_s = 0.0;
  hardware::Vec3 target_sensor_ut = hardware::Vec3::Zero();
  hardware::Vec3 measured_ut = hardware::Vec3::Zero();    // mean of the point's valid samples
  hardware::Vec3 set_a = hardware::Vec3::Zero();
  hardware::Vec3 readback_a = hardware::Vec3::Zero();
  double sensor_rate_hz = 0.0;  // measured over the point's samples (0 when fewer than two)
  // Every sensor's reading at this point, the primary (measured_ut above) first.
  struct SensorReading {
    std::string sensor;
    hardware::Vec3 measured_ut = hardware::Vec3::Zero();
    double rate_hz = 0.0;
  };
  std::vector<SensorReading> sensors;
};

// A reading of an instrument outside a sweep's points (the reference during earth_field).
struct ReadingEvent {
  std::string role;           // "sensor" or "reference"
  hardware::Vec3 field_ut = hardware::Vec3::Zero();
  double rate_hz = 0.0;
};

struct SweepEndEvent {
  int step = 0;
  std::string sweep;
  long points = 0;            // points of this sweep on disk
  std::string measurements_path;   // the csv, whole and synced when this is called
};

// One update of a playback, once its row is on disk (playback.csv).
struct PlaybackEvent {
  long update = 0;             // 0-based, over every loop
  long updates_total = 0;      // of the whole playback, every loop
  double t_s = 0.0;            // the update's time in the profile as scheduled
  hardware::Vec3 target_ut = hardware::Vec3::Zero();     // the field commanded, coil frame
  hardware::Vec3 reference_ut = hardware::Vec3::Zero();  // the reference's reading after it
  hardware::Vec3 sensor_ut = hardware::Vec3::Zero();
  hardware::Vec3 set_a = hardware::Vec3::Zero();
  hardware::Vec3 readback_a = hardware::Vec3::Zero();
  double tracking_ut = 0.0;      // |reference - target| at this update
  double tracking_rms_ut = 0.0;  // over this invocation's updates so far
};

class RunObserver {
 public:
  virtual ~RunObserver() = default;
  virtual void on_state(const std::string& /*from*/, const std::string& /*to*/, const std::string& /*reason*/) {}
  virtual void on_step(const StepEvent&) {}
  virtual void on_point(const PointEvent&) {}
  virtual void on_reading(const ReadingEvent&) {}
  virtual void on_sweep_end(const SweepEndEvent&) {}
  virtual void on_playback_update(const PlaybackEvent&) {}
  virtual void on_earth_field(const hardware::Vec3& /*earth_field_ut*/, const hardware::Vec3& /*sigma_ut*/) {}
  // The operator is asked something; `kind` is "confirm" (a prompt) or "resume" (after a pause).
  // The text is the one the terminal shows.
  virtual void on_prompt(const std::string& /*kind*/, const std::string& /*text*/) {}
  virtual void on_prompt_answered() {}
  // Log lines at info and above, as campaign.log has them.
  virtual void on_log(const std::string& /*level*/, const std::string& /*line*/) {}
  virtual void on_done(const std::string& /*outcome*/, const std::string& /*reason*/, const std::string& /*run_dir*/) {}
};

}  // namespace helmcal::sequencer
