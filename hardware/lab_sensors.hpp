#pragma once
// The magnetometers under calibration: `sensors: {NAME: {...}}`, or the one-sensor form `sensor:`
// (one sensor named "sensor"). A satellite often flies two (one on the ADCS board, one on the
// structure or a boom, of different types); one campaign calibrates them all in the same sweeps.
// docs/lab-config.md lists the keys.
#include <optional>
#include <string>
#include <vector>

#include "common/yaml_reader.hpp"
#include "hardware/serial/magnetometer_config.hpp"
#include "hardware/units.hpp"

namespace helmcal::hardware {

enum class SensorKind {
  hmc5883l_bridge,  // the HMC5883L behind the bridge sketch (docs/protocols.md): gain, rate, self-test
  line,             // any magnetometer streaming three values a line, read like the reference
};
const char* to_string(SensorKind kind);

struct LabSensor {
  std::string name = "sensor";   // a C identifier: it prefixes the sensor's calibration.h
  SensorKind kind = SensorKind::hmc5883l_bridge;
  SensorConfig bridge;           // kind == hmc5883l_bridge
  ReferenceConfig line;          // kind == line: the reference's keys (format, unit, axes, ...)
  // From the coil centre, in the fixture (satellite body) frame: it turns with the fixture.
  std::optional<Vec3> position_m;
  std::string mounting;          // free text for the report ("ADCS board, +Z face")

  const SerialSettings& serial() const { return kind == SensorKind::line ? line.serial : bridge.serial; }
  double rate_hz() const { return kind == SensorKind::line ? line.rate_hz : bridge.rate_hz; }
};

// The name one-sensor labs and runs use.
inline constexpr const char* kSingleSensorName = "sensor";

// From the top level: exactly one of `sensor:` and `sensors:`. Refuses at file:line a duplicate
// name, a name that is not a C identifier, an unknown type or key.
std::vector<LabSensor> parse_lab_sensors(const yaml::Section& top, const std::string& file);

}  // namespace helmcal::hardware
