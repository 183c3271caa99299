#pragma once
// Whether the lab can keep a playback's schedule, counted as the campaign-time prediction counts
// a sweep: every request the driver makes per update (status before and after, the setpoint
// writes of the ramp, the readback polled until within tolerance, the readback the engine reads
// after), each polarity flip where a channel's current changes sign (ramp to zero, outputs off,
// the relay, outputs on), each link at its own pace (max_requests_per_s), and the reference's
// reading the engine waits for. An update that needs more time than its interval to the next one
// falls behind the profile; the refusal says at which speed the lab keeps every update.
#include <string>
#include <vector>

#include "hardware/units.hpp"
#include "playback/profile.hpp"
#include "sequencer/supply_figures.hpp"

namespace helmcal::sequencer {

using hardware::Mat3;
using hardware::Vec3;

// A playback unrolled into its updates, as step_playback.cpp schedules them.
struct PlaybackPlan {
  playback::Profile profile;
  double speed = 1.0;
  std::vector<double> wall_t_s;         // each update's scheduled time, s from the first
  std::vector<Vec3> current_a;          // what each update commands
  std::vector<std::size_t> sample;      // the profile sample each update plays
};

// I = K^-1 (R b - E) for each update. E is the measured ambient field when known; before the run
// (validate) it is not, and the currents of the profile alone (E = 0) say where its signs change.
PlaybackPlan playback_plan(const playback::Profile& profile, int loop, double speed, const Mat3& k_ut_per_a,
                           const Mat3& fixture_to_coil, const Vec3& earth_field_ut);

struct PlaybackPace {
  double seconds = 0;          // from the first update to the end of the last, as the lab would run it
  long updates = 0;
  long flips = 0;              // polarity relay changes over the playback
  // The update (after the first, which ramps from zero) that overruns its interval the most, and
  // what it needs; worst_update < 0 when every update fits.
  long worst_update = -1;
  double worst_needed_s = 0;
  double worst_interval_s = 0;
  std::vector<long> worst_requests;    // per link, at that update
  long worst_flips = 0;
  double worst_ratio = 0;              // needed / interval over the updates after the first
  double holdable_speed = 0;           // speed / worst_ratio: the fastest speed every update fits
};

// `reference_rate_hz`: the engine waits for one reference reading after each update.
PlaybackPace pace_playback(const PlaybackPlan& plan, const SupplyFigures& supply, double reference_rate_hz);

// Throws InputError "PROFILE:LINE: t_s = T s: update U needs ... ; the lab keeps speed S" when an
// update overruns its interval. `config_path` names the lab config in the message.
PlaybackPace check_playback_pace(const PlaybackPlan& plan, const SupplyFigures& supply, double reference_rate_hz,
                                 const std::string& config_path);

}  // namespace helmcal::sequencer
