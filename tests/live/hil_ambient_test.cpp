// The ambient change of `helmcal hil` (live/hil_ambient.hpp, docs/hil.md "The ambient field"): a
// monitor sample becomes d = m - K_m I - E_m with the currents it was taken at, and one whose line
// began before the coils had settled after they were commanded (hil.monitor_settle_ms) is passed
// over, as is an unusable one.
#include <gtest/gtest.h>

#include "live/hil_ambient.hpp"

namespace hil_ambient_unit_test {

using namespace helmcal;
using hardware::Mat3;
using hardware::Vec3;
using namespace std::chrono_literals;

struct Rig {
  sequencer::MonitorBaseline baseline{Vec3(10.0, -2.0, 30.0), Mat3::Identity() * 30.0};
  // filter_s 0: the filter keeps the latest sample, so each d is seen as made.
  live::HilAmbient ambient{baseline, 0.0, std::chrono::duration_cast<Clock::Duration>(20ms)};
  Clock::SteadyTime t0 = Clock::SteadyTime{} + 10s;

  // A sample of the monitor whose line began at t0 + `after`, reading the field the coils make at
  // `current_a` with the ambient change `d_ut`.
  hardware::MagSample sample(std::chrono::milliseconds after, const Vec3& current_a, const Vec3& d_ut) const {
    hardware::MagSample s;
    s.arrived_after = t0 + after;
    s.time = std::chrono::system_clock::time_point{} + 10s + after;
    s.field_ut = baseline.coil_matrix_ut_per_a * current_a + baseline.earth_field_ut + d_ut;
    return s;
  }
};

TEST(HilAmbientChange, ASampleIsMadeWithTheCurrentsItWasTakenAtOnceTheCoilsSettled) {
  Rig r;
  const Vec3 i1(0.1, -0.2, 0.3), i2(-0.4, 0.0, 0.5);
  r.ambient.coils_commanded(r.t0, i1);
  EXPECT_FALSE(r.ambient.add(r.sample(5ms, i1, Vec3(0.2, 0.0, 0.0))));  // the coils still moving
  EXPECT_TRUE(r.ambient.empty());
  EXPECT_TRUE(r.ambient.add(r.sample(25ms, i1, Vec3(0.2, 0.1, 0.0))));
  EXPECT_LT((r.ambient.value_ut() - Vec3(0.2, 0.1, 0.0)).norm(), 1e-12);
  // A sample that came before the next command is taken with the currents before it.
  EXPECT_TRUE(r.ambient.add(r.sample(60ms, i1, Vec3(0.3, 0.1, 0.0))));
  r.ambient.coils_commanded(r.t0 + 70ms, i2);
  // One whose line began before the command, given after it, was measured while the coils moved.
  EXPECT_FALSE(r.ambient.add(r.sample(65ms, i2, Vec3(5.0, 5.0, 5.0))));
  EXPECT_FALSE(r.ambient.add(r.sample(85ms, i2, Vec3(5.0, 5.0, 5.0))));
  EXPECT_LT((r.ambient.value_ut() - Vec3(0.3, 0.1, 0.0)).norm(), 1e-12);
  EXPECT_TRUE(r.ambient.add(r.sample(95ms, i2, Vec3(0.45, 0.0, 0.0))));
  EXPECT_LT((r.ambient.value_ut() - Vec3(0.45, 0.0, 0.0)).norm(), 1e-12) << "d made with the old currents";
  EXPECT_EQ(r.ambient.used(), 3);
  EXPECT_EQ(r.ambient.passed_over(), 3);
}

TEST(HilAmbientChange, AnUnusableSampleIsPassedOver) {
  Rig r;
  r.ambient.coils_commanded(r.t0, Vec3::Zero());
  hardware::MagSample flagged = r.sample(30ms, Vec3::Zero(), Vec3::Zero());
  flagged.overflow = true;
  EXPECT_FALSE(r.ambient.add(flagged));
  hardware::MagSample nan = r.sample(40ms, Vec3::Zero(), Vec3::Zero());
  nan.field_ut(1) = std::nan("");
  EXPECT_FALSE(r.ambient.add(nan));
  EXPECT_TRUE(r.ambient.empty());
}

}  // namespace hil_ambient_unit_test
