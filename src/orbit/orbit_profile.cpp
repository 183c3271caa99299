#include "orbit/orbit_profile.hpp"

#include <fmt/format.h>

#include <Eigen/Geometry>

#include <cmath>

#include "common/error.hpp"

namespace helmcal::orbit {

Attitude parse_attitude(std::string_view text) {
  if (text == "inertial") return Attitude::inertial;
  if (text == "lvlh") return Attitude::lvlh;
  throw InputError(fmt::format("--attitude '{}': give inertial or lvlh", text));
}

Eigen::Matrix3d body_from_teme(Attitude attitude, const TemeState& state) {
  if (attitude == Attitude::inertial) return Eigen::Matrix3d::Identity();
  const Eigen::Vector3d z = -state.position_km.normalized();
  const Eigen::Vector3d y = z.cross(state.velocity_km_s).normalized();
  const Eigen::Vector3d x = y.cross(z);
  Eigen::Matrix3d rows;
  rows.row(0) = x.transpose();
  rows.row(1) = y.transpose();
  rows.row(2) = z.transpose();
  return rows;
}

std::vector<ProfileRow> orbit_profile(const StateAt& state_at, const ProfileRequest& request,
                                      const Igrf& model) {
  if (!(request.step_s > 0.0)) {
    throw InputError(fmt::format("--step-s {}: the step must be a positive number of seconds", request.step_s));
  }
  if (!(request.duration_s >= 0.0)) {
    throw InputError(fmt::format("--duration-s {}: the duration must be zero or more seconds", request.duration_s));
  }
  const double first_year = decimal_year(request.start);
  const double last_year = decimal_year(request.start.plus_seconds(request.duration_s));
  if (first_year < model.first_year() || last_year > model.last_year()) {
    throw InputError(fmt::format("--start: IGRF-14 covers {:.0f} to {:.0f}; the profile spans {:.3f} to {:.3f}",
                                 model.first_year(), model.last_year(), first_year, last_year));
  }
  // Counted, not accumulated, so the last row's time is exact; 1e-9 absorbs a duration that is a
  // multiple of the step up to rounding.
  const auto count = static_cast<std::size_t>(std::floor(request.duration_s / request.step_s + 1e-9)) + 1;
  std::vector<ProfileRow> rows;
  rows.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    ProfileRow row;
    row.t_s = static_cast<double>(i) * request.step_s;
    row.time = request.start.plus_seconds(row.t_s);
    const TemeState state = state_at(row.time);
    const double gmst = gmst_rad(row.time);
    row.where = ecef_to_geodetic(teme_to_ecef(state.position_km, gmst));
    const Eigen::Vector3d b_ned_nt = model.field_ned_nt(decimal_year(row.time), row.where.latitude_deg,
                                                        row.where.longitude_deg, row.where.altitude_km);
    row.b_ned_ut = b_ned_nt / 1000.0;
    const Eigen::Vector3d b_teme_ut = ecef_to_teme(ned_axes_in_ecef(row.where) * row.b_ned_ut, gmst);
    row.b_body_ut = request.scale * (body_from_teme(request.attitude, state) * b_teme_ut);
    rows.push_back(row);
  }
  return rows;
}

}  // namespace helmcal::orbit
