// Security properties (docs/reliability.md) that hold without a running campaign:
//  - the simulator's sockets are bound to loopback (read back from the kernel, /proc/net/tcp,
//    not from what the simulator says it did);
//  - no procedure can command a current beyond the lab's limits: validation refuses it, and the
//    driver refuses it even when validation is bypassed (the simulated supply never sees it).
// The Riden register-map test lives with the driver: tests/hardware/modbus_supply_test.cpp
// (ModbusSupply.RidenMapWritesOnlyItsRegistersAndFlipsSafely). Run-folder clobbering is tested
// through `helmcal run` in tests/cli/run_test.cpp.
#include <gtest/gtest.h>

#include <atomic>
#include <fstream>
#include <sstream>
#include <thread>

#include "common/error.hpp"
#include "hardware/assembly/lab.hpp"
#include "hardware/assembly/lab_with_operator.hpp"
#include "hardware/sim/simulated_lab.hpp"
#include "sequencer/engine.hpp"
#include "sequencer/procedure.hpp"
#include "support/eventually.hpp"
#include "tests/support/engine_options.hpp"
#include "tests/support/fake_operator.hpp"
#include "tests/support/subprocess.hpp"

namespace {

using namespace helmcal;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

const std::string kSimulated = std::string(HELMCAL_SOURCE_DIR) + "/config/simulated.yaml";

// Local addresses (hex "AABBCCDD", as the kernel prints them) of the listening IPv4 and IPv6
// TCP sockets on `port`.
std::vector<std::string> listening_addresses(int port) {
  std::vector<std::string> out;
  for (const char* table : {"/proc/net/tcp", "/proc/net/tcp6"}) {
    std::ifstream in(table);
    std::string line;
    std::getline(in, line);  // header
    while (std::getline(in, line)) {
      std::istringstream fields(line);
      std::string slot, local, remote, state;
      fields >> slot >> local >> remote >> state;
      const auto colon = local.rfind(':');
      if (state != "0A" || colon == std::string::npos) continue;  // 0A = LISTEN
      if (std::stoi(local.substr(colon + 1), nullptr, 16) == port) out.push_back(local.substr(0, colon));
    }
  }
  return out;
}

int port_of(const std::string& endpoint) { return std::stoi(endpoint.substr(endpoint.rfind(':') + 1)); }

TEST(Security, SimulatorListensOnLoopbackOnly) {
  const hardware::LabConfig config = hardware::load_lab_config(kSimulated);
  sim::SimulatedLab lab(config);
  lab.start();
  const sim::Endpoints e = lab.endpoints();
  for (const std::string& endpoint : {e.modbus, e.control}) {
    SCOPED_TRACE(endpoint);
    const auto addresses = listening_addresses(port_of(endpoint));
    ASSERT_FALSE(addresses.empty()) << "nothing listens on " << endpoint;
    for (const std::string& a : addresses) {
      // 127.0.0.1 in the kernel's little-endian hex; IPv6 ::1 would be ...01000000.
      EXPECT_TRUE(a == "0100007F" || a == "00000000000000000000000001000000") << "bound to " << a;
    }
  }
  // The serial instruments are pseudo-terminals: local to this machine by construction, and
  // not readable by other users.
  for (const std::string& device : {e.sensor, e.reference}) {
    const auto perms = fs::status(fs::canonical(device)).permissions();
    EXPECT_EQ(perms & fs::perms::others_read, fs::perms::none) << device;
    EXPECT_EQ(perms & fs::perms::others_write, fs::perms::none) << device;
  }
}

sequencer::LabLimits limits_of(const hardware::LabConfig& c) {
  sequencer::LabLimits l;
  l.matrix_ut_per_a = c.coils.matrix_ut_per_a;
  l.earth_field_max_ut = c.coils.earth_field_max_ut;
  l.max_current_a = c.supply.limits.max_current_a;
  l.config_path = c.source_path;
  return l;
}

const std::string kOverLimit =
    "metadata: {name: over-limit}\n"
    "steps:\n"
    "  - earth_field: {current_a: 0.5, samples: 2, settle_s: 0.05, verify_ut: [[0, 0, 0]], max_error_ut: 5.0}\n"
    "  - sweep: {orientation: initial, points: 4, field_ut: 150, samples: 1, settle_s: 0}\n";

TEST(Security, ValidationRefusesAProcedureBeyondTheCurrentLimit) {
  const hardware::LabConfig config = hardware::load_lab_config(kSimulated);
  const sequencer::Procedure p = sequencer::parse_procedure(kOverLimit, "over-limit.yaml");
  try {
    sequencer::check_physics(p, limits_of(config));
    FAIL() << "a 150 uT sweep passed the physics check with a 3 A limit";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("over-limit.yaml:4:"), std::string::npos) << what;
    EXPECT_NE(what.find("3 A"), std::string::npos) << what;
  }
  // The shipped procedures all pass against the shipped simulated lab (so the check is not a
  // blanket refusal).
  for (const char* name : {"quick-check.yaml", "skcube-preflight.yaml", "four-orientation.yaml"}) {
    EXPECT_NO_THROW(sequencer::check_physics(
        sequencer::load_procedure(std::string(HELMCAL_SOURCE_DIR) + "/procedures/" + name), limits_of(config)))
        << name;
  }
}

TEST(Security, DriverRefusesCurrentsBeyondItsLimitWhenValidationIsBypassed) {
  hardware::LabConfig config = hardware::load_lab_config(kSimulated);
  sim::SimulatedLab lab(config);
  lab.start();
  hardware::LabConfig driven = lab.lab_config();
  const double limit_a = 1.0;  // below what the sweep asks (150 uT / 40 uT/A = 3.75 A)
  driven.supply.limits.max_current_a = limit_a;
  hardware::Lab drivers = sim::make_lab_with_operator(driven);

  const sequencer::Procedure p = sequencer::parse_procedure(kOverLimit, "over-limit.yaml");  // no check_physics

  // Watch the simulated device itself: the largest setpoint it was ever given.
  std::atomic<bool> stop{false};
  std::atomic<double> max_seen_a{0.0};
  std::thread watch([&] {
    while (!stop) {
      const double m = lab.supply().setpoint_a().cwiseAbs().maxCoeff();
      if (m > max_seen_a) max_seen_a = m;
      std::this_thread::sleep_for(1ms);
    }
  });

  test_support::TempDir run_dir("bypass");
  test_support::FakeOperator op;
  op.resume_answer = false;
  sequencer::Interrupts irq;
  const sequencer::EngineOptions o = test_support::engine_options(run_dir.path().string(), op, irq);
  sequencer::EngineLab engine_lab{drivers.supply.get(), &drivers.sensor(), drivers.reference.get(),
                                  drivers.fixture.get(), driven.coils.matrix_ut_per_a,
                                  driven.coils.earth_field_max_ut, {}};
  sequencer::RunSummary summary;
  try {
    summary = sequencer::Engine(p, engine_lab, o).run();
  } catch (const std::exception& e) {
    summary.outcome = sequencer::RunState::failed;
    summary.reason = e.what();
  }
  // The engine has returned, so every setpoint it wrote is already past; the watch saw each one
  // that lasted a millisecond or more.
  stop = true;
  watch.join();
  // The device slews its output down on its own tick: wait (bounded) for it to get there.
  EXPECT_TRUE(helmcal::testing::eventually([&] { return lab.supply().output_a().norm() < 1e-3; }));
  EXPECT_NE(summary.outcome, sequencer::RunState::done) << summary.reason;
  EXPECT_NE(summary.reason.find("limit"), std::string::npos) << summary.reason;
  EXPECT_LE(max_seen_a.load(), limit_a + 1e-3) << "the device was told more than the driver's limit";
  EXPECT_FALSE(lab.supply().outputs_on());
  EXPECT_LT(lab.supply().output_a().norm(), 1e-3);
}

}  // namespace
