// Fuzz target: the HMC5883L bridge's sample lines (hardware/serial/hmc5883l_bridge.hpp), through
// the driver's public entry point on a real pseudo-terminal: whatever bytes the bridge streams,
// read() returns well-formed samples or throws HardwareError (too many bad lines), and the line
// assembler neither loses the line after the noise nor grows without bound. The first input byte
// picks checksum on/off and the axis map, the rest is streamed as sent.
#include <cmath>
#include <string>

#include "fuzz/fuzz_support.hpp"
#include "fuzz/fuzz_target.hpp"
#include "fuzz/pty_responder.hpp"
#include "hardware/hardware_error.hpp"
#include "hardware/serial/hmc5883l_bridge.hpp"
#include "hardware/serial/line_checksum.hpp"

namespace helmcal::fuzz::bridge_line {

constexpr int kSentinelCounts = 1357;  // a sample no axis map turns into another sentinel

bool is_sentinel(const hardware::MagSample& s) {
  return std::abs(s.raw[0]) == kSentinelCounts && std::abs(s.raw[1]) == kSentinelCounts &&
         std::abs(s.raw[2]) == kSentinelCounts;
}

}  // namespace helmcal::fuzz::bridge_line

HELMCAL_FUZZ_TARGET(bridge_line) {
  using namespace std::chrono_literals;
  using namespace helmcal::fuzz::bridge_line;
  if (size < 1) return 0;
  const bool checksum = (data[0] & 1) != 0;
  const std::string sentinel_payload = "S," + std::to_string(kSentinelCounts) + "," +
                                       std::to_string(kSentinelCounts) + "," + std::to_string(kSentinelCounts);
  // "\n" first ends whatever partial line the input left, so the sentinel is always a line.
  const std::string stream = std::string(as_text(data + 1, size - 1)) + "\n" +
                             (checksum ? hardware::with_checksum(sentinel_payload) : sentinel_payload) + "\r\n";

  PtyResponder bridge_end(stream);
  hardware::SensorConfig config;
  config.serial.path = bridge_end.slave_path();
  config.checksum = checksum;
  if (data[0] & 2) config.axes = hardware::AxisMap{{0, 1, 2}, {1, -1, 1}};
  config.open_timeout = 2000ms;
  config.command_timeout = 500ms;
  config.reconnect_attempts = 0;
  hardware::Hmc5883lBridge sensor(config);
  try {
    sensor.open();
  } catch (const hardware::HardwareError& e) {
    unexpected("bridge_line", std::string("open failed against the fuzz bridge: ") + e.what());
  }
  // Every line of the input is at most one sample; the sentinel must come within that many reads.
  for (std::size_t reads = 0; reads <= size + 1; ++reads) {
    hardware::MagSample s;
    try {
      s = sensor.read(1000ms);
    } catch (const hardware::HardwareError& e) {
      const std::string what = e.what();
      if (what.find("bad lines in a row") != std::string::npos) break;  // refused as documented
      unexpected("bridge_line", "the sample after the noise was lost: " + what);
    } catch (const std::exception& e) {
      unexpected("bridge_line", e.what());
    }
    if (is_sentinel(s)) break;
    for (int k = 0; k < 3; ++k) {
      const bool overflow_axis = s.raw[static_cast<std::size_t>(k)] == hardware::kHmcOverflow;
      if (overflow_axis != std::isnan(s.field_ut[k])) unexpected("bridge_line", "overflow flag and field disagree");
      if (overflow_axis && !s.overflow) unexpected("bridge_line", "-4096 not flagged as overflow");
    }
  }
  sensor.close();
  return 0;
}
