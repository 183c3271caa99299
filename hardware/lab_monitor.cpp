#include "hardware/lab_monitor.hpp"

#include <algorithm>

namespace helmcal::hardware {

namespace {
// The keys of the section the reference's parser does not read.
const std::vector<std::string_view> kMonitorKeys{"position_m", "note"};
// The keys of `use: reference`, the reference itself at the monitor's place.
const std::vector<std::string_view> kReferenceMonitorKeys{"use", "position_m", "note"};
// Closer than this to the centre, the monitor would sit in the test volume.
constexpr double kMinDistanceFromCentreM = 0.05;
}  // namespace

std::optional<LabMonitor> parse_lab_monitor(const yaml::Section& top, const std::string& file) {
  if (!top.has("monitor")) return std::nullopt;
  const YAML::Node node = top.get("monitor");
  if (!node || node.IsNull()) {
    throw yaml::error(file, node, "the section 'monitor:' is empty: give its serial:, tag: and position_m: "
                                  "(docs/lab-config.md), or use: reference and position_m: to use the "
                                  "reference as the monitor, or remove it");
  }
  LabMonitor m;
  const yaml::Section f(file, node, "monitor");
  if (f.has("use")) {
    f.choice("use", {"reference"});
    m.is_reference = true;
    // The reference is read through its own section: a port or line format here would describe
    // a second instrument, which this form does not have.
    for (const auto& kv : node) {
      const std::string key = kv.first.as<std::string>();
      if (std::find(kReferenceMonitorKeys.begin(), kReferenceMonitorKeys.end(), key) != kReferenceMonitorKeys.end()) {
        continue;
      }
      throw yaml::error(file, kv.first,
                        "monitor." + key + " with use: reference: the monitor is then the reference magnetometer, "
                        "read through the reference: section's port and format; remove " + key +
                        " (monitor: takes only use, position_m and note then), or remove use: reference to give "
                        "the monitor its own port");
    }
  } else {
    m.line = parse_reference_config(node, file, "monitor", kMonitorKeys);
    m.line.role = "monitor magnetometer";
    m.line.section = "monitor";
  }
  const auto p = f.triple("position_m");
  if (!p) {
    f.fail("position_m", std::string(m.is_reference ? "is missing: give where the reference stands as the monitor "
                                                       "after the Earth-field estimate"
                                                     : "is missing: give where the monitor stands") +
                         ", [x, y, z] in metres from the coil centre "
                         "(coil frame), e.g. [0.6, 0, 0]");
  }
  m.position_m = Vec3((*p)[0], (*p)[1], (*p)[2]);
  if (m.position_m.norm() < kMinDistanceFromCentreM) {
    f.fail("position_m", "puts the monitor at the coil centre, where the satellite sits: give its place away from "
                         "the test volume (metres from the centre)");
  }
  f.read("note", m.note);
  return m;
}

}  // namespace helmcal::hardware
