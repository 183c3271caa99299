// `monitor: {use: reference}` in the lab config: the reference itself as the monitor, at its
// monitoring place. Read with its place and note, no port of its own (no second instrument, no
// second lock), and its mistakes refused at their place: a line key beside use: reference, an
// unknown use, a missing place, a place at the centre, and a simulated monitor of its own.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <iterator>

#include "common/error.hpp"
#include "hardware/assembly/lab.hpp"
#include "hardware/lab_config.hpp"
#include "hardware/lab_lock.hpp"
#include "hardware/sim/simulated_lab.hpp"

namespace reference_monitor_config_test {

using namespace helmcal;

const std::string kLab = std::string(HELMCAL_SOURCE_DIR) + "/config/simulated-drifting-reference-monitor.yaml";
const std::string kSeparate = std::string(HELMCAL_SOURCE_DIR) + "/config/simulated-drifting.yaml";

std::string text_of(const std::string& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// The shipped lab with `from` replaced by `to`, read as if it were the shipped file.
std::string error_of(const std::string& from, const std::string& to) {
  std::string text = text_of(kLab);
  const auto at = text.find(from);
  if (at == std::string::npos) return "the test's text '" + from + "' is not in the config";
  text.replace(at, from.size(), to);
  try {
    sim::check_simulated_lab(hardware::parse_lab_config(YAML::Load(text), kLab));
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(ReferenceMonitorConfig, TheShippedLabReadsTheReferenceAsItsMonitorWithNoPortOfItsOwn) {
  const hardware::LabConfig c = hardware::load_lab_config(kLab);
  ASSERT_TRUE(c.monitor.has_value());
  EXPECT_TRUE(c.monitor->is_reference);
  EXPECT_TRUE(c.monitor->position_m.isApprox(hardware::Vec3(0.22, 0.0, -0.18)));
  EXPECT_NE(c.monitor->note.find("the reference"), std::string::npos);
  EXPECT_NO_THROW(sim::check_simulated_lab(c));
  // No second instrument to build and no second port to lock: one fewer than the separate monitor's lab.
  EXPECT_EQ(hardware::make_lab(c).monitor, nullptr);
  const hardware::LabConfig separate = hardware::load_lab_config(kSeparate);
  ASSERT_FALSE(separate.monitor->is_reference);
  EXPECT_EQ(hardware::lab_endpoints(c).size() + 1, hardware::lab_endpoints(separate).size());
}

TEST(ReferenceMonitorConfig, ALineKeyBesideUseReferenceIsRefusedAtTheKey) {
  const std::string e = error_of("  use: reference\n", "  use: reference\n  serial: {path: /dev/ttyUSB3}\n");
  // The monitor section's third line: `monitor:`, `use:`, then the serial key.
  const std::string text = text_of(kLab);
  const auto line = 1 + std::count(text.begin(), text.begin() + static_cast<long>(text.find("  use: reference")), '\n') + 1;
  EXPECT_EQ(e.rfind(kLab + ":" + std::to_string(line) + ":3: monitor.serial with use: reference", 0), 0u) << e;
  EXPECT_NE(e.find("remove serial"), std::string::npos) << e;
  EXPECT_NE(error_of("  use: reference\n", "  use: reference\n  tag: F\n").find("monitor.tag with use: reference"),
            std::string::npos);
}

TEST(ReferenceMonitorConfig, AnUnknownUseAMissingOrCentralPlaceAndASimulatedMonitorAreRefused) {
  const std::string use = error_of("  use: reference\n", "  use: fluxgate\n");
  EXPECT_NE(use.find("monitor.use"), std::string::npos) << use;
  EXPECT_NE(use.find("reference"), std::string::npos) << use;
  const std::string place = "  position_m: [0.22, 0.0, -0.18]\n";
  const std::string missing = error_of(place, "");
  EXPECT_NE(missing.find("monitor.position_m is missing: give where the reference stands as the monitor"),
            std::string::npos)
      << missing;
  EXPECT_EQ(missing.rfind(kLab + ":", 0), 0u) << missing;
  EXPECT_NE(error_of(place, "  position_m: [0.0, 0.01, 0.0]\n").find("at the coil centre"), std::string::npos);
  const std::string simulated =
      error_of("  ambient:\n", "  monitor:\n    noise_ut: 0.001\n    rate_hz: 50\n  ambient:\n");
  EXPECT_NE(simulated.find("simulation.monitor describes a separate monitor"), std::string::npos) << simulated;
}

}  // namespace reference_monitor_config_test
