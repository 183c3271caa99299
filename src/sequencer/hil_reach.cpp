#include "sequencer/hil_reach.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "calibration/earth_field.hpp"
#include "sequencer/supply_model.hpp"

namespace helmcal::sequencer::hil {

ReachCheck check_reach(const Reach& reach, const Vec3& field_ut, const std::optional<Vec3>& from_a, double period_s,
                       const Vec3& ambient_change_ut) {
  ReachCheck out;
  const Vec3 ambient_ut = reach.earth_field_ut + ambient_change_ut;
  out.current_a = calibration::compensation_currents_a(reach.coil_matrix_ut_per_a, ambient_ut, field_ut);
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(out.current_a(i)) || std::abs(out.current_a(i)) > reach.max_current_a) {
      out.refusal = fmt::format(
          "field ({:g}, {:g}, {:g}) uT needs {:.3f} A on {}, beyond supply.limits.max_current_a {:g} A (with the "
          "ambient field ({:.2f}, {:.2f}, {:.2f}) uT cancelled): ask for a smaller field",
          field_ut(0), field_ut(1), field_ut(2), out.current_a(i), hardware::kAxisNames[static_cast<std::size_t>(i)],
          reach.max_current_a, ambient_ut(0), ambient_ut(1), ambient_ut(2));
      return out;
    }
  }
  if (from_a && reach.max_slew_a_per_s > 0) {
    const double step_max_a = reach.max_slew_a_per_s * period_s;
    for (int i = 0; i < 3; ++i) {
      const double step_a = std::abs(out.current_a(i) - (*from_a)(i));
      if (step_a > step_max_a) {
        out.refusal = fmt::format(
            "field ({:g}, {:g}, {:g}) uT moves {} by {:.3f} A, more than supply.limits.max_slew_a_per_s {:g} A/s "
            "allows in one update period of {:.4g} s ({:.3f} A): ask for smaller steps",
            field_ut(0), field_ut(1), field_ut(2), hardware::kAxisNames[static_cast<std::size_t>(i)], step_a,
            reach.max_slew_a_per_s, period_s, step_max_a);
        return out;
      }
    }
  }
  return out;
}

double update_budget_hz(const SupplyFigures& supply, double step_a) {
  SupplyModel model(supply);
  const Vec3 start_a = Vec3::Constant(0.1);  // positive: no polarity relay moves from rest
  model.set_currents(start_a);  // the first set of a connection, which settles
  const double from_s = model.now_s();
  model.command_currents(start_a + Vec3::Constant(step_a));
  const double needed_s = model.now_s() - from_s;
  return needed_s > 0 ? 1.0 / needed_s : std::numeric_limits<double>::infinity();
}

}  // namespace helmcal::sequencer::hil
