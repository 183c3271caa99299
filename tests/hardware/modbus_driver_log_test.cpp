// The Modbus driver writes its warnings to the logger it is given, not to spdlog's default one:
// a run passes its campaign logger, and a retried request must show there.
#include <gtest/gtest.h>

#include <spdlog/logger.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>

#include <sstream>

#include "hardware/modbus/modbus_coil_supply.hpp"
#include "modbus_sim_fixture.hpp"

namespace helmcal::hardware {
namespace {

using testing::SimSupplyRig;
using testing::sim_supply_config;

SupplyConfig busy_tolerant_config(const SimSupplyRig& rig) {
  // Enough retries that a busy burst is always ridden out; a short backoff keeps the test quick.
  return sim_supply_config(rig.server.port(),
                           "link: {type: tcp, host: 127.0.0.1, port: " + std::to_string(rig.server.port()) +
                               ", response_timeout_ms: 200, retries: 8, reconnect_backoff_ms: 1, "
                               "reconnect_backoff_max_ms: 4}");
}

TEST(ModbusDriverLog, RetriedRequestsAreWarningsInTheInjectedLogger) {
  SimSupplyRig rig;
  std::ostringstream lines;
  auto log = std::make_shared<spdlog::logger>("test", std::make_shared<spdlog::sinks::ostream_sink_mt>(lines));
  ModbusCoilSupply supply(busy_tolerant_config(rig), real_clock(), log);
  supply.activate();
  rig.server.set_faults({.exception_probability = 0.3, .exception_code = 6, .seed = 11});
  for (const Vec3& p : {Vec3(0.2, 0.0, 0.0), Vec3(0.0, -0.3, 0.1), Vec3(0.0, 0.0, 0.0)}) supply.set_currents(p);
  rig.server.set_faults({});
  supply.deactivate();
  ASSERT_GT(rig.server.stats().exceptions, 0u) << "no fault was injected";
  log->flush();
  const std::string text = lines.str();
  EXPECT_NE(text.find("[warning]"), std::string::npos) << text;
  EXPECT_NE(text.find("failed (Slave device or server is busy); retrying"), std::string::npos) << text;
  // One warning per failed attempt, each retried (none ran out of its eight retries: set_currents returned).
  std::size_t warnings = 0;
  for (std::size_t at = text.find("retrying"); at != std::string::npos; at = text.find("retrying", at + 1)) {
    ++warnings;
  }
  EXPECT_EQ(warnings, supply.link_stats().failures) << text;
}

TEST(ModbusDriverLog, WithoutALoggerTheDefaultOneIsUsed) {
  EXPECT_EQ(driver_log_or_default(nullptr), spdlog::default_logger());
}

}  // namespace
}  // namespace helmcal::hardware
