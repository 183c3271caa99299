// The guarded supply (the coil-driving commands' supply when a guardian watches it) passes each
// kind of change to the supply it guards as it came: a hardware-in-the-loop command must stay a
// command, not become a change that waits for the coils to settle.
#include <gtest/gtest.h>

#include <memory>

#include "hardware/coil_supply.hpp"
#include "hardware/hardware_error.hpp"
#include "session/guardian_client.hpp"

namespace guarded_supply_test {

using helmcal::hardware::Vec3;

// Counts which path each change took; no guardian is started (the outputs never go on).
class PathCountingSupply final : public helmcal::hardware::CoilSupply {
 public:
  std::string describe() const override { return "path-counting supply"; }
  const helmcal::hardware::SupplyLimits& limits() const override { return limits_; }
  void configure() override {}
  void activate() override {}
  void deactivate() override {}
  void set_currents(const Vec3& current_a) override {
    ++settled_sets;
    current_a_ = current_a;
  }
  helmcal::hardware::CommandedCurrents command_currents(const Vec3& current_a) override {
    ++commands;
    current_a_ = current_a;
    return {current_a + Vec3::Constant(0.001), std::nullopt};  // a readback not yet settled
  }
  Vec3 read_currents() override { return current_a_; }
  helmcal::hardware::SupplyStatus status() override { return {false, current_a_, current_a_, {}}; }

  int settled_sets = 0;
  int commands = 0;

 private:
  helmcal::hardware::SupplyLimits limits_{3.0, 10.0, 0.001};
  Vec3 current_a_ = Vec3::Zero();
};

TEST(GuardedSupply, ACommandReachesTheGuardedSupplyAsACommand) {
  auto inner = std::make_unique<PathCountingSupply>();
  PathCountingSupply& seen = *inner;
  helmcal::session::GuardedSupply guarded(std::move(inner), helmcal::session::GuardianLaunch{});
  const Vec3 read_a = guarded.command_currents(Vec3(0.1, -0.2, 0.3)).read_a;
  EXPECT_EQ(seen.commands, 1);
  EXPECT_EQ(seen.settled_sets, 0) << "the command was turned into a settling change";
  EXPECT_TRUE(read_a.isApprox(Vec3(0.101, -0.199, 0.301))) << read_a.transpose();
  guarded.set_currents(Vec3(0.2, 0.0, 0.0));
  EXPECT_EQ(seen.settled_sets, 1);
  EXPECT_EQ(seen.commands, 1);
}

}  // namespace guarded_supply_test
