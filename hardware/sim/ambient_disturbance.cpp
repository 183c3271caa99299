#include "hardware/sim/ambient_disturbance.hpp"

#include <cmath>
#include <numbers>

#include "common/yaml_reader.hpp"

namespace helmcal::sim {

namespace {

// SplitMix64: a stateless hash, so the noise at a moment is the same whoever asks for it.
std::uint64_t mix(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

double unit_interval(std::uint64_t h) { return (static_cast<double>(h >> 11) + 0.5) / 9007199254740992.0; }

// A standard normal value for (seed, period, axis), by Box-Muller.
double normal_at(std::uint64_t seed, std::int64_t period, int axis) {
  const std::uint64_t base = mix(seed ^ mix(static_cast<std::uint64_t>(period) * 4 + static_cast<std::uint64_t>(axis)));
  const double u1 = unit_interval(base);
  const double u2 = unit_interval(mix(base));
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

}  // namespace

bool step_is_on(const AmbientStep& step, double t_s) {
  if (t_s < step.at_s) return false;
  double since_s = t_s - step.at_s;
  if (step.every_s > 0) since_s = std::fmod(since_s, step.every_s);
  return since_s < step.for_s;
}

Vec3 ambient_change_ut(const AmbientDisturbance& d, double t_s) {
  if (t_s < 0) return Vec3::Zero();
  Vec3 change = d.drift_ut_per_min * (t_s / 60.0);
  for (const AmbientStep& step : d.steps) {
    if (step_is_on(step, t_s)) change += step.ut;
  }
  if (d.noise_ut > 0) {
    const auto period = static_cast<std::int64_t>(std::floor(t_s / kAmbientNoisePeriodS));
    for (int axis = 0; axis < 3; ++axis) change[axis] += d.noise_ut * normal_at(d.seed, period, axis);
  }
  return change;
}

AmbientDisturbance parse_ambient_disturbance(const YAML::Node& node, const std::string& file) {
  AmbientDisturbance d;
  if (!node || node.IsNull()) return d;
  const yaml::Section f(file, node, "simulation.ambient", {"drift_ut_per_min", "steps", "noise_ut", "seed"});
  f.read_vec3("drift_ut_per_min", d.drift_ut_per_min);
  if (auto v = f.number_in("noise_ut", 0.0, 10.0)) d.noise_ut = *v;
  f.read("seed", d.seed);
  if (!f.has("steps")) return d;
  const YAML::Node list = f.get("steps");
  if (!list.IsSequence()) {
    throw f.error_at(list, "simulation.ambient.steps must be a list of {at_s, for_s, ut: [x, y, z], every_s}");
  }
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string name = "simulation.ambient.steps[" + std::to_string(i) + "]";
    const yaml::Section s(file, list[i], name, {"at_s", "for_s", "ut", "every_s"});
    for (const char* key : {"at_s", "for_s", "ut"}) {
      if (!s.has(key)) s.fail(key, "is missing: a step needs at_s, for_s and ut: [x, y, z]");
    }
    AmbientStep step;
    step.at_s = *s.non_negative("at_s");
    step.for_s = *s.positive("for_s");
    s.read_vec3("ut", step.ut);
    if (auto every = s.positive("every_s")) {
      step.every_s = *every;
      if (!(step.for_s < step.every_s)) {
        s.fail("for_s", "must be shorter than every_s: a step that comes back every every_s has to go away in between");
      }
    }
    d.steps.push_back(step);
  }
  return d;
}

}  // namespace helmcal::sim
