// The engine with the reference as the monitor (`monitor: {use: reference}`): the earth_field step
// has the (fake) operator move it once, with the outputs off, the sweeps record the ambient change
// it reads, and a run resumed after the move asks for the reference at its monitoring place again.
#include <gtest/gtest.h>

#include "runfolder/measurements_file.hpp"
#include "sequencer/fake_campaign.hpp"

namespace helmcal::sequencer {
namespace reference_monitor_engine_test {

using test::FakeCampaign;

TEST(ReferenceMonitorEngine, TheMoveComesOnceAtTheEstimateAndAgainWhenAResumedRunStarts) {
  FakeCampaign b("reference-monitor");
  const Vec3 place(0.22, 0.0, -0.18);
  b.reference_as_monitor_at_m = place;
  // Abort in the middle of the second sweep, after the move.
  int seen_in_second_sweep = 0;
  const RunSummary first = b.run(false, [&](int step, long) {
    if (step == 6 && ++seen_in_second_sweep == 8) b.irq.request_abort();
  });
  ASSERT_EQ(first.outcome, RunState::aborted);
  ASSERT_EQ(b.fixture.reference_places.size(), 1u);
  EXPECT_EQ(b.fixture.reference_places[0], place);
  EXPECT_FALSE(b.fixture.outputs_on_while_turning);

  const RunSummary second = b.resume();
  ASSERT_EQ(second.outcome, RunState::done) << second.reason;
  ASSERT_EQ(b.fixture.reference_places.size(), 2u) << "the resumed run did not ask for the reference at its place";
  EXPECT_EQ(b.fixture.reference_places[1], place);
  EXPECT_FALSE(b.fixture.outputs_on_while_turning);
  // Every point once, each with the ambient change the reference read at its place.
  long rows = 0;
  for (const runfolder::MeasurementRow& r : runfolder::read_measurements(b.dir + "/measurements.csv")) {
    ++rows;
    ASSERT_TRUE(r.ambient_ut.has_value()) << r.orientation << " point " << r.point;
  }
  EXPECT_EQ(rows, 4 * 20 * 2);
  EXPECT_EQ(first.points_measured + second.points_measured, 80);
}

}  // namespace reference_monitor_engine_test
}  // namespace helmcal::sequencer
