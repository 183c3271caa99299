#pragma once
// The monitor magnetometer (`monitor:` of the lab config, docs/lab-config.md): a magnetometer
// that stays at its own place in the cage, away from the test volume, and watches the ambient
// field through the whole campaign. Two forms: a separate instrument, read like the reference
// (the same line-format driver and keys), or `use: reference`, the reference itself, moved to
// the monitor's place after the Earth-field estimate (docs/ambient.md). What both add is where
// it stands.
#include <optional>
#include <string>

#include "common/yaml_reader.hpp"
#include "hardware/serial/magnetometer_config.hpp"
#include "hardware/units.hpp"

namespace helmcal::hardware {

struct LabMonitor {
  // True for `use: reference`: the monitor is the reference instrument, and `line` is unused
  // (the reference's own section says how it is read; it has no port of its own).
  bool is_reference = false;
  ReferenceConfig line;  // a separate monitor: the reference's keys (serial, format, tag, unit, axes, ...)
  // Metres from the coil centre, in the coil frame: the monitor does not turn with the fixture.
  Vec3 position_m = Vec3::Zero();
  std::string note;      // free text for the report ("on the cage's floor frame, +x side")
};

// The `monitor:` section when the top level has one. Refuses at file:line an unknown key, a
// missing position_m, a monitor at the centre (where the satellite sits), and `use: reference`
// beside a key of the line format (the reference's own section has those).
std::optional<LabMonitor> parse_lab_monitor(const yaml::Section& top, const std::string& file);

}  // namespace helmcal::hardware
