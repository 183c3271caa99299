#include "hardware/sim/sim_serial_yaml.hpp"

namespace helmcal::sim {

hardware::Vec3 read_vec3(const hardware::YamlFields& f, const char* key, const hardware::Vec3& fallback) {
  if (!f.has(key)) return fallback;
  const YAML::Node list = f.get(key);
  hardware::Vec3 v = fallback;
  bool ok = list.IsSequence() && list.size() == 3;
  for (std::size_t k = 0; ok && k < 3; ++k) {
    try {
      v[static_cast<Eigen::Index>(k)] = list[k].as<double>();
    } catch (const YAML::Exception&) {
      ok = false;
    }
  }
  if (!ok) f.fail(key, "must be a list of three numbers [x, y, z]");
  return v;
}

SerialFaults parse_serial_faults(const YAML::Node& node, const std::string& file, const std::string& section) {
  SerialFaults faults;
  if (!node || node.IsNull()) return faults;
  const hardware::YamlFields f(node, file, section);
  f.allow_only({"garbage_probability", "partial_probability", "stalled", "unplugged", "overflow"});
  f.read("garbage_probability", faults.garbage_probability, "a probability 0..1");
  f.read("partial_probability", faults.partial_probability, "a probability 0..1");
  for (const char* key : {"garbage_probability", "partial_probability"}) {
    const double p = std::string(key) == "garbage_probability" ? faults.garbage_probability : faults.partial_probability;
    if (!(p >= 0.0 && p <= 1.0)) f.fail(key, "must be between 0 and 1");
  }
  f.read("stalled", faults.stalled, "true or false");
  f.read("unplugged", faults.unplugged, "true or false");
  f.read("overflow", faults.overflow, "true or false");
  return faults;
}

}  // namespace helmcal::sim
