#pragma once
// How the simulated lab's ambient field moves over a campaign (`simulation.ambient:`,
// docs/simulation.md): a slow ramp (the building's steel warming, the diurnal variation), steps
// that come and go (a lift, a car in the yard), and a noise that is the room's, not an
// instrument's. The change is uniform over the cage: its sources are metres away, so every
// instrument in the cage (sensor, reference, monitor) sees the same change at the same moment.
#include <cstdint>
#include <vector>

#include <yaml-cpp/yaml.h>

#include <string>

#include "hardware/units.hpp"

namespace helmcal::sim {

using hardware::Vec3;

struct AmbientStep {
  double at_s = 0;        // from the world's start
  double for_s = 0;       // how long it stays
  Vec3 ut = Vec3::Zero(); // its size, coil frame
  double every_s = 0;     // > 0: it comes back every every_s from at_s on (a lift's round trips)
};

struct AmbientDisturbance {
  Vec3 drift_ut_per_min = Vec3::Zero();  // coil frame
  std::vector<AmbientStep> steps;
  // 1 sigma per axis, held for kAmbientNoisePeriodS: the room's slow magnetic noise, common to
  // every instrument (an instrument's own noise is its own config's).
  double noise_ut = 0;
  std::uint64_t seed = 11;

  bool none() const { return drift_ut_per_min.isZero(0.0) && steps.empty() && noise_ut == 0; }
};

// The room's noise holds each value this long: far slower than any instrument's sample, so the
// instruments that sample within it see the same value.
inline constexpr double kAmbientNoisePeriodS = 0.1;

// Whether the step is on at `t_s` (its own start inclusive, its end exclusive).
bool step_is_on(const AmbientStep& step, double t_s);

// The change of the ambient field (uT, coil frame) at `t_s` after the world's start: the ramp,
// the steps that are on and the noise. Zero before the start.
Vec3 ambient_change_ut(const AmbientDisturbance& d, double t_s);

// The `simulation.ambient:` section; a null node is no disturbance. Throws InputError naming
// file:line:column.
AmbientDisturbance parse_ambient_disturbance(const YAML::Node& node, const std::string& file);

}  // namespace helmcal::sim
