// The live model's playback part: each update's event sets "playback" and appends its trace
// entry, and the trace keeps only the last kTraceTail updates (a 90-minute orbit at 1 Hz must not
// grow the snapshot every page loads without bound).
#include <gtest/gtest.h>

#include "live/live_state.hpp"

namespace helmcal::live {
namespace {

using nlohmann::json;

json playback_event(long update) {
  return {{"type", "playback"},
          {"playback", {{"updates_done", update + 1}, {"updates_total", 700}}},
          {"trace", {{"update", update}, {"target_ut", {1.0, 2.0, 3.0}}, {"reference_ut", {1.0, 2.0, 3.1}}}}};
}

TEST(LiveState, APlaybackKeepsItsLatestUpdateAndTheLastTraceTailUpdates) {
  LiveState state;
  EXPECT_TRUE(state.snapshot()["playback"].is_null());
  EXPECT_TRUE(state.snapshot()["playback_trace"].empty());
  const long updates = static_cast<long>(LiveState::kTraceTail) + 100;
  for (long u = 0; u < updates; ++u) state.apply(playback_event(u));
  const json& s = state.snapshot();
  EXPECT_EQ(s["playback"]["updates_done"], updates);
  ASSERT_EQ(s["playback_trace"].size(), LiveState::kTraceTail);
  EXPECT_EQ(s["playback_trace"].front()["update"], 100);
  EXPECT_EQ(s["playback_trace"].back()["update"], updates - 1);
  EXPECT_FALSE(s.contains("trace")) << "the per-event trace entry is not a field of the model";
}

}  // namespace
}  // namespace helmcal::live
