#include "hardware/sim/sim_serial_yaml.hpp"

namespace helmcal::sim {

SerialFaults parse_serial_faults(const YAML::Node& node, const std::string& file, const std::string& section) {
  SerialFaults faults;
  if (!node || node.IsNull()) return faults;
  const yaml::Section f(file, node, section, {"garbage_probability", "partial_probability", "stalled", "unplugged",
                                              "overflow"});
  if (auto p = f.number_in("garbage_probability", 0.0, 1.0)) faults.garbage_probability = *p;
  if (auto p = f.number_in("partial_probability", 0.0, 1.0)) faults.partial_probability = *p;
  f.read("stalled", faults.stalled);
  f.read("unplugged", faults.unplugged);
  f.read("overflow", faults.overflow);
  return faults;
}

}  // namespace helmcal::sim
