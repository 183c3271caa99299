// The order a sweep visits its points: the same point set whatever the order, and on a lab whose
// channels reverse by polarity relays a walk that switches each relay a few times per sweep, not
// at every other point.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>

#include "calibration/earth_field.hpp"
#include "calibration/sphere_points.hpp"
#include "hardware/orientation.hpp"
#include "sequencer/sweep_order.hpp"

namespace helmcal::sequencer {
namespace {

const Mat3 kMatrix = Mat3::Identity() * 40.0;
const Vec3 kEarth(20.0, 1.5, 43.5);

bool is_permutation_of_all(std::vector<long> order, std::size_t n) {
  std::sort(order.begin(), order.end());
  std::vector<long> all(n);
  std::iota(all.begin(), all.end(), 0L);
  return order == all;
}

// The relay switches the driver makes along `order`, from the relays' rest (all positive): one per
// channel whose current's sign changes (a zero current keeps the relay where it is).
long flips_along(const std::vector<long>& order, const std::vector<Vec3>& currents_a) {
  std::array<int, 3> sign{1, 1, 1};
  long flips = 0;
  for (long p : order) {
    const Vec3& i_a = currents_a[static_cast<std::size_t>(p)];
    for (int c = 0; c < 3; ++c) {
      if (i_a(c) == 0) continue;
      const int s = i_a(c) > 0 ? 1 : -1;
      if (s != sign[static_cast<std::size_t>(c)]) {
        sign[static_cast<std::size_t>(c)] = s;
        ++flips;
      }
    }
  }
  return flips;
}

std::vector<Vec3> sweep_currents(const SweepStep& step, const std::vector<Vec3>& directions) {
  std::vector<Vec3> out;
  const Mat3 r = hardware::rotation(step.orientation);
  for (const Vec3& d : directions) out.push_back(calibration::compensation_currents_a(kMatrix, kEarth, r * (step.field_ut * d)));
  return out;
}

TEST(SweepOrder, TheRelayAwareWalkSwitchesEachRelayAFewTimesPerSweep) {
  for (Orientation o : {Orientation::initial, Orientation::z180, Orientation::y180, Orientation::x180}) {
    SweepStep step;
    step.orientation = o;
    const std::vector<Vec3> directions = calibration::equal_area_points(200);
    const std::vector<Vec3> currents_a = sweep_currents(step, directions);
    const std::vector<long> walk = sweep_visit_order(step, directions, kMatrix, kEarth, {true, true, true});
    const std::vector<long> sphere = nearest_neighbour_order(directions);
    ASSERT_TRUE(is_permutation_of_all(walk, directions.size()));
    // A Gray-code walk over the 8 sign patterns changes one relay between groups: 7 at most.
    EXPECT_LE(flips_along(walk, currents_a), 7) << hardware::to_string(o);
    // The sphere's own nearest-neighbour path crosses a channel's zero every few points.
    EXPECT_GT(flips_along(sphere, currents_a), 4 * flips_along(walk, currents_a)) << hardware::to_string(o);
  }
}

TEST(SweepOrder, OnlyTheRelayedChannelsGroupThePoints) {
  SweepStep step;
  const std::vector<Vec3> directions = calibration::equal_area_points(120);
  const std::vector<Vec3> currents_a = sweep_currents(step, directions);
  const std::vector<long> walk = relay_aware_order(currents_a, {false, false, true});
  ASSERT_TRUE(is_permutation_of_all(walk, directions.size()));
  // One relayed channel: its positive points, then its negative ones, one switch in all.
  long switches = 0;
  for (std::size_t k = 1; k < walk.size(); ++k) {
    const bool before = currents_a[static_cast<std::size_t>(walk[k - 1])](2) < 0;
    const bool now = currents_a[static_cast<std::size_t>(walk[k])](2) < 0;
    if (before != now) ++switches;
  }
  EXPECT_EQ(switches, 1);
  EXPECT_GE(currents_a[static_cast<std::size_t>(walk.front())](2), 0.0) << "the walk starts where the relays rest";
}

TEST(SweepOrder, WithoutRelaysOrAskedForIndexOrderTheSweepKeepsItsPath) {
  SweepStep step;
  const std::vector<Vec3> directions = calibration::equal_area_points(50);
  EXPECT_EQ(sweep_visit_order(step, directions, kMatrix, kEarth, {false, false, false}),
            nearest_neighbour_order(directions));
  step.nearest_neighbour_order = false;
  std::vector<long> index(directions.size());
  std::iota(index.begin(), index.end(), 0L);
  EXPECT_EQ(sweep_visit_order(step, directions, kMatrix, kEarth, {true, true, true}), index);
}

// Resume computes the order again from the journal's E_hat and K (exact doubles): the same inputs
// give the same walk, and another Earth field may give another.
TEST(SweepOrder, TheWalkIsAFunctionOfTheCurrents) {
  SweepStep step;
  const std::vector<Vec3> directions = calibration::equal_area_points(200);
  const auto a = sweep_visit_order(step, directions, kMatrix, kEarth, {true, true, true});
  const auto b = sweep_visit_order(step, directions, kMatrix, kEarth, {true, true, true});
  EXPECT_EQ(a, b);
  const auto other = sweep_visit_order(step, directions, kMatrix, Vec3(-30, 10, -40), {true, true, true});
  EXPECT_NE(a, other);
}

}  // namespace
}  // namespace helmcal::sequencer
