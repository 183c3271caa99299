#include "session/coils_made_safe.hpp"

#include <unistd.h>

#include <chrono>
#include <thread>

#include <fmt/format.h>

#include "hardware/assembly/lab.hpp"
#include "hardware/serial/exclusive_tty.hpp"
#include "session/lab_source.hpp"

namespace helmcal::session {

namespace {

using namespace std::chrono_literals;

// How long the port may stay taken after the parent died (the kernel closes its descriptors as
// it exits; a Modbus TCP server notices the closed connection at once, a serial port is free then).
constexpr auto kReconnectFor = 10s;
constexpr auto kVerifyFor = 3s;

std::string amps(const hardware::Vec3& a) { return fmt::format("{:.4f} {:.4f} {:.4f} A", a(0), a(1), a(2)); }

// The parent set TIOCEXCL on its RTU supply tty; the flag belongs to the tty, which stays open
// after the parent died because this process inherited the lab lock's descriptor of the same
// device node. Cleared here (no privilege needed), or an unprivileged guardian's own open of the
// port would fail with EBUSY. The inherited descriptors are the only ttys this process has.
void release_inherited_tty_claims() {
  for (int fd = 3; fd < 1024; ++fd) {
    if (::isatty(fd)) hardware::release_exclusive_tty(fd);
  }
}

}  // namespace

SafeOutcome make_coils_safe(const std::string& config_path, const std::function<void(const std::string&)>& log,
                            const std::string& origin_path) {
  release_inherited_tty_claims();
  // The same lab-building code every session uses, so the guardian reaches every link the lab has.
  LabSource source(config_path, origin_path);
  hardware::Lab lab = hardware::make_lab(source.config());
  hardware::CoilSupply& supply = *lab.supply;
  const auto deadline = std::chrono::steady_clock::now() + kReconnectFor;
  std::string last_error;
  while (true) {
    try {
      supply.configure();
      break;
    } catch (const std::exception& e) {
      if (last_error != e.what()) log(fmt::format("waiting for the supply: {}", e.what()));
      last_error = e.what();
      if (std::chrono::steady_clock::now() >= deadline) {
        return {false, "could not reach the supply within 10 s: " + last_error};
      }
      std::this_thread::sleep_for(50ms);
    }
  }
  hardware::SupplyStatus before;
  try {
    before = supply.status();
  } catch (const std::exception& e) {
    log(fmt::format("status before: {}", e.what()));
  }
  log(fmt::format("connected to {}: outputs {}, readback {}", supply.describe(), before.outputs_on ? "on" : "off",
                  amps(before.readback_a)));
  supply.deactivate();  // a fresh driver: ramps down from what the device measures, setpoints 0, outputs off
  const auto verify_until = std::chrono::steady_clock::now() + kVerifyFor;
  hardware::SupplyStatus after;
  while (true) {
    try {
      after = supply.status();
      if (!after.outputs_on && after.readback_a.cwiseAbs().maxCoeff() <= supply.limits().readback_tolerance_a) break;
    } catch (const std::exception& e) {
      log(fmt::format("verify: {}", e.what()));
    }
    if (std::chrono::steady_clock::now() >= verify_until) {
      return {false, fmt::format("after the ramp the device still reads outputs {}, {}: turn the supply off by hand",
                                 after.outputs_on ? "on" : "off", amps(after.readback_a))};
    }
    std::this_thread::sleep_for(20ms);
  }
  return {true, fmt::format("{}: before outputs {} readback {}; after outputs off readback {}", supply.describe(),
                            before.outputs_on ? "on" : "off", amps(before.readback_a), amps(after.readback_a))};
}

}  // namespace helmcal::session
