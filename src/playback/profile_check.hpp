#pragma once
// The whole profile against the supply, before anything moves (and by `helmcal validate`): every
// current within supply.limits.max_current_a, every current step within the slew limit. (Whether
// the links keep the schedule is sequencer/playback_pace.hpp: it needs the driver's requests.) First with the configured K and any ambient field up to
// coils.earth_field_max_ut (as sweeps are checked), then again with the measured E_hat and K.
#include <optional>
#include <string>

#include "calibration/earth_field.hpp"
#include "playback/profile.hpp"

namespace helmcal::playback {

using calibration::Mat3;

struct SupplyEnvelope {
  Mat3 coil_matrix_ut_per_a = Mat3::Identity();
  double max_current_a = 0.0;
  double max_slew_a_per_s = 0.0;
  std::string config_path;  // for messages
};

// The ambient field: either only a bound on |E| (before the earth_field step), or the estimate.
struct AmbientField {
  std::optional<Vec3> earth_field_ut;       // E_hat, measured
  double earth_field_max_ut = kDefaultEarthFieldMaxUt;  // used while E_hat is unknown
};

struct PlaybackTiming {
  double speed = 1.0;  // profile seconds per wall-clock second
  // Fixture frame to coil frame (the fixture's orientation); identity = the initial orientation.
  Mat3 fixture_to_coil = Mat3::Identity();
};

struct ProfileNeeds {
  Vec3 max_current_a = Vec3::Zero();        // largest |I| per axis over the profile
  Vec3 max_slew_a_per_s = Vec3::Zero();     // largest |dI/dt| per axis
  double max_update_rate_hz = 0.0;          // 1 / the shortest wall-clock interval
};

// The currents a target needs: I = K^-1 (R b - E_hat) when E_hat is known; else the worst case
// over |E| <= E_max per axis (|row_j(K^-1) R b| + |row_j(K^-1)| E_max).
Vec3 needed_currents_a(const Mat3& k, const AmbientField& ambient, const Vec3& coil_field_ut);

// Throws InputError at the first sample that fails: "FILE:LINE: t_s = T s: <figure> but <limit>
// (<config>); <what to do>". Returns the figures of a profile that passes.
ProfileNeeds check_profile(const Profile& profile, const SupplyEnvelope& supply, const AmbientField& ambient,
                           const PlaybackTiming& timing);

}  // namespace helmcal::playback
