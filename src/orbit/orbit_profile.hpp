#pragma once
// An orbit's field as a playback profile: where the satellite is (geodetic), the IGRF-14 main
// field there in north-east-down, and the same field in the satellite's body frame for the
// chosen attitude. `helmcal orbit` writes these rows; the last three columns are the profile.
#include <Eigen/Core>

#include <functional>
#include <string_view>
#include <vector>

#include "orbit/earth_frames.hpp"
#include "orbit/igrf.hpp"
#include "orbit/sgp4.hpp"
#include "orbit/utc_time.hpp"

namespace helmcal::orbit {

enum class Attitude {
  inertial,  // body axes = TEME axes
  lvlh,      // x along the velocity (its part normal to the radius), z to nadir, y = z cross x
};
Attitude parse_attitude(std::string_view text);  // "inertial" | "lvlh", else InputError

struct ProfileRequest {
  UtcTime start;
  double duration_s = 0.0;
  double step_s = 1.0;
  Attitude attitude = Attitude::inertial;
  double scale = 1.0;  // multiplies the body-frame field (the profile columns) only
};

struct ProfileRow {
  double t_s = 0.0;
  UtcTime time;
  Geodetic where;
  Eigen::Vector3d b_ned_ut;
  Eigen::Vector3d b_body_ut;
};

// The TEME state at a UTC instant (from SGP4 or a Kepler orbit).
using StateAt = std::function<TemeState(const UtcTime&)>;

// Rows at t = 0, step, 2 step, ... up to duration (inclusive when it falls on a step).
// Throws InputError for a non-positive step, a negative duration or a date IGRF-14 does not cover.
std::vector<ProfileRow> orbit_profile(const StateAt& state_at, const ProfileRequest& request,
                                      const Igrf& model = Igrf::igrf14());

// The body-frame axes (rows) of an attitude, in TEME, for a TEME state.
Eigen::Matrix3d body_from_teme(Attitude attitude, const TemeState& state);

}  // namespace helmcal::orbit
