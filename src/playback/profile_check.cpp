#include "playback/profile_check.hpp"

#include <fmt/format.h>

#include <Eigen/LU>

#include <cmath>

#include "common/error.hpp"

namespace helmcal::playback {
namespace {

constexpr const char* kAxes = "xyz";

}  // namespace

Vec3 needed_currents_a(const Mat3& k, const AmbientField& ambient, const Vec3& coil_field_ut) {
  if (ambient.earth_field_ut) {
    return calibration::compensation_currents_a(k, *ambient.earth_field_ut, coil_field_ut).cwiseAbs();
  }
  return calibration::worst_case_currents_a(k, coil_field_ut, ambient.earth_field_max_ut);
}

ProfileNeeds check_profile(const Profile& profile, const SupplyEnvelope& supply, const AmbientField& ambient,
                           const PlaybackTiming& timing) {
  const Mat3& k = supply.coil_matrix_ut_per_a;
  if (!k.allFinite() || std::abs(k.determinant()) < 1e-9) {
    throw InputError(fmt::format("{}: coils.matrix_ut_per_a is singular: the coils cannot make every field",
                                 supply.config_path));
  }
  if (!(timing.speed > 0.0)) throw InputError(fmt::format("--speed {}: give a positive factor", timing.speed));
  const Mat3 k_inv = k.inverse();
  const char* ambient_text = ambient.earth_field_ut ? "with the measured ambient field" : "with an ambient field up to";
  ProfileNeeds needs;
  for (std::size_t i = 0; i < profile.samples.size(); ++i) {
    const ProfileSample& s = profile.samples[i];
    const Vec3 coil_field = timing.fixture_to_coil * s.field_ut;
    const Vec3 need = needed_currents_a(k, ambient, coil_field);
    for (int j = 0; j < 3; ++j) {
      needs.max_current_a(j) = std::max(needs.max_current_a(j), need(j));
      if (need(j) > supply.max_current_a) {
        throw InputError(fmt::format(
            "{}: t_s = {} s: the field ({:.3f}, {:.3f}, {:.3f}) uT needs {:.4f} A on axis {} {} {}, but the supply "
            "allows {} A (supply.limits.max_current_a in {}); scale the profile down (helmcal orbit --scale) or "
            "raise supply.limits.max_current_a if the coils and the supply are rated for more",
            profile.where(i), s.t_s, s.field_ut.x(), s.field_ut.y(), s.field_ut.z(), need(j), kAxes[j],
            ambient_text,
            ambient.earth_field_ut ? fmt::format("({:.2f}, {:.2f}, {:.2f}) uT", ambient.earth_field_ut->x(),
                                                 ambient.earth_field_ut->y(), ambient.earth_field_ut->z())
                                   : fmt::format("{} uT", ambient.earth_field_max_ut),
            supply.max_current_a, supply.config_path));
      }
    }
    if (i == 0) continue;  // the supply ramps to the first sample before the clock starts
    const ProfileSample& prev = profile.samples[i - 1];
    const double wall_dt_s = (s.t_s - prev.t_s) / timing.speed;
    // The ambient field cancels in a current step: dI = K^-1 R db, exact even before E_hat is known.
    const Vec3 step_a = k_inv * timing.fixture_to_coil * (s.field_ut - prev.field_ut);
    for (int j = 0; j < 3; ++j) {
      const double slew = std::abs(step_a(j)) / wall_dt_s;
      needs.max_slew_a_per_s(j) = std::max(needs.max_slew_a_per_s(j), slew);
      if (slew > supply.max_slew_a_per_s) {
        throw InputError(fmt::format(
            "{}: t_s = {} s: axis {} must change by {:.4f} A in {:.4g} s ({:.3f} A/s), but the supply slews at most "
            "{} A/s (supply.limits.max_slew_a_per_s in {}); slow the profile down (--speed below {:.3g}) or smooth it",
            profile.where(i), s.t_s, kAxes[j], step_a(j), wall_dt_s, slew, supply.max_slew_a_per_s,
            supply.config_path, timing.speed * supply.max_slew_a_per_s / slew));
      }
    }
    const double rate_hz = 1.0 / wall_dt_s;
    needs.max_update_rate_hz = std::max(needs.max_update_rate_hz, rate_hz);
  }
  return needs;
}

}  // namespace helmcal::playback
