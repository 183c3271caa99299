// The flush soak's stall canary (hardware/sim_avr/tool/stall_canary.hpp): how much of a read's
// window its recorded stalls cover, and when that makes a slow read the machine's; and the
// simulated sensor's late ticks it counts beside them.
#include <gtest/gtest.h>

#include <chrono>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

#include "hardware/sim/sim_sensor.hpp"
#include "hardware/sim/world.hpp"
#include "hardware/sim_avr/tool/stall_canary.hpp"

namespace stall_canary_test {

using helmcal::soak::Clock;
using helmcal::soak::Stall;
using namespace std::chrono_literals;

const Clock::time_point t0{};

// A tick due at `due` whose canary woke at `woke` and whose byte came out of the pty at `arrived`.
Stall stall(std::chrono::milliseconds due, std::chrono::milliseconds woke, std::chrono::milliseconds arrived) {
  return {t0 + due, t0 + woke, t0 + arrived};
}

double overdue_ms(const std::vector<Stall>& stalls, std::chrono::milliseconds from, std::chrono::milliseconds to,
                  Clock::time_point Stall::*end_of = &Stall::arrived) {
  return std::chrono::duration<double, std::milli>(helmcal::soak::overdue_within(stalls, t0 + from, t0 + to, end_of))
      .count();
}

TEST(StallCanary, CountsOnlyThePartOfEachStallInsideTheReadsWindow) {
  const std::vector<Stall> stalls{stall(10ms, 20ms, 20ms), stall(30ms, 30ms, 35ms)};
  EXPECT_DOUBLE_EQ(overdue_ms(stalls, 15ms, 32ms), 7.0);   // 5 of the first, 2 of the second
  EXPECT_DOUBLE_EQ(overdue_ms(stalls, 21ms, 29ms), 0.0);   // between them
  EXPECT_DOUBLE_EQ(overdue_ms(stalls, 0ms, 100ms), 15.0);  // both whole
  EXPECT_DOUBLE_EQ(overdue_ms({}, 0ms, 100ms), 0.0);
}

TEST(StallCanary, TheWakesAloneLeaveOutTheBytesWayThroughThePty) {
  // The first tick woke 10 ms late; the second woke on time and its byte took 5 ms.
  const std::vector<Stall> stalls{stall(10ms, 20ms, 20ms), stall(30ms, 30ms, 35ms)};
  EXPECT_DOUBLE_EQ(overdue_ms(stalls, 0ms, 100ms, &Stall::woke), 10.0);
  EXPECT_DOUBLE_EQ(overdue_ms(stalls, 25ms, 100ms, &Stall::woke), 0.0);
}

TEST(StallCanary, ASlowReadIsTheMachinesOnlyWhenTheStallCoversItsExcess) {
  const double limit_ms = 2 * 1000.0 / 75;  // two sample periods at the chip's 75 Hz
  EXPECT_TRUE(helmcal::soak::slow_because_of_the_machine(40.0, 14.0, limit_ms));   // 26.0 ms without it
  EXPECT_FALSE(helmcal::soak::slow_because_of_the_machine(40.0, 13.0, limit_ms));  // 27.0 ms: still slow
  EXPECT_FALSE(helmcal::soak::slow_because_of_the_machine(2000.0, 0.0, limit_ms)); // a silence, canary on time
}

TEST(LateTicks, KeepsOnlyTicksLaterThanItsMarkAndCountsTheirLatenessInTheWindow) {
  helmcal::soak::LateTicks late(500us);
  late.record(t0 + 10ms, t0 + 10ms + 400us);  // within the timer's slack: not kept
  late.record(t0 + 20ms, t0 + 28ms);          // the simulator's thread ran 8 ms late
  EXPECT_EQ(late.count(), 1u);
  EXPECT_DOUBLE_EQ(late.overdue_within(t0, t0 + 100ms).count(), 8.0);
  EXPECT_DOUBLE_EQ(late.overdue_within(t0 + 24ms, t0 + 100ms).count(), 4.0);
  EXPECT_DOUBLE_EQ(late.overdue_within(t0, t0 + 15ms).count(), 0.0);
  EXPECT_DOUBLE_EQ(late.worst().count(), 8.0);
}

TEST(LateTicks, ASimulatedSensorReportsWhenEachTickWasDueAndRan) {
  helmcal::sim::World world({});
  helmcal::sim::SimSensorConfig c;
  c.rate_hz = 200;
  helmcal::sim::SimSensorDevice sensor(world, c);
  std::mutex mutex;
  std::vector<std::pair<Clock::time_point, Clock::time_point>> ticks;
  sensor.observe_ticks([&](Clock::time_point due, Clock::time_point ran) {
    std::lock_guard lock(mutex);
    ticks.emplace_back(due, ran);
  });
  sensor.start();
  std::this_thread::sleep_for(100ms);
  sensor.stop();
  std::lock_guard lock(mutex);
  ASSERT_GE(ticks.size(), 2u);
  for (std::size_t i = 0; i < ticks.size(); ++i) {
    EXPECT_GE(ticks[i].second, ticks[i].first) << "a tick ran before it was due";
    // A period apart, or more when the device fell far behind and did not burst to catch up.
    if (i > 0) {
      EXPECT_GE(ticks[i].first - ticks[i - 1].first, std::chrono::microseconds(5000)) << "tick " << i;
    }
  }
}

}  // namespace stall_canary_test
