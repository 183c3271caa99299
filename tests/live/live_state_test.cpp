// The live model: a point gives one coverage entry per sensor, each naming its sensor, and every
// sensor's latest reading, fed from the engine's events through the real observer and server and
// read back from GET /state; the playback part: each update's event sets "playback" and appends
// its trace entry, and the trace keeps only the last kTraceTail updates (a 90-minute orbit at
// 1 Hz must not grow the snapshot every page loads without bound).
#include <gtest/gtest.h>

#include <chrono>
#include <map>
#include <set>

#include "live/live_observer.hpp"
#include "live/live_server.hpp"
#include "live/live_state.hpp"
#include "tests/live/http_client.hpp"
#include "tests/live/two_sensors.hpp"

namespace helmcal::live {
namespace {

using nlohmann::json;

json state_of(LiveServer& server) {
  server.flush(std::chrono::seconds(5));
  return json::parse(test::http_request(server.port(), "GET", "/state").body);
}

void expect_vec_near(const json& v, const Eigen::Vector3d& expected, const std::string& what) {
  ASSERT_TRUE(v.is_array() && v.size() == 3) << what << ": " << v.dump();
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(v[k].get<double>(), expected(k), 1e-9) << what << " axis " << k;
}

// The boom sensor is optional and is left out after the first sweep (as a failed optional sensor
// is): its map keeps its points and the panel its last reading, the primary's goes on.
TEST(LiveState, TwoSensorsGiveEachPointOneCoverageEntryPerSensorWithItsOwnReading) {
  LiveServer server(ServerOptions{});
  LiveObserver observer(server);
  long done = 0;
  for (long p = 0; p < 5; ++p) observer.on_point(test::point_event("initial", p, {test::kAdcs, test::kBoom}, ++done, 8));
  for (long p = 0; p < 3; ++p) observer.on_point(test::point_event("z180", p, {test::kAdcs}, ++done, 8));
  const json s = state_of(server);

  std::map<std::string, std::vector<json>> by_sensor;
  for (const json& c : s["coverage"]) by_sensor[c.value("sensor", "")].push_back(c);
  ASSERT_EQ(by_sensor.size(), 2u) << s["coverage"].dump();
  ASSERT_EQ(by_sensor["adcs"].size(), 8u);
  ASSERT_EQ(by_sensor["boom"].size(), 5u);
  for (const auto& [name, entries] : by_sensor) {
    const test::SensorTruth& truth = name == "adcs" ? test::kAdcs : test::kBoom;
    std::map<std::string, long> per_sweep;
    for (const json& c : entries) {
      const std::string sweep = c["sweep"];
      const long point = per_sweep[sweep]++;
      const Eigen::Vector3d target = test::target_of(sweep, point);
      expect_vec_near(c["target_ut"], target, name + " target");
      expect_vec_near(c["measured_ut"], truth.reading_ut(target), name + " " + sweep + " point " + std::to_string(point));
    }
    EXPECT_EQ(per_sweep["initial"], 5) << name;
    EXPECT_EQ(per_sweep["z180"], name == "adcs" ? 3 : 0) << name;
  }

  // The panel: every sensor's latest reading, the primary first.
  ASSERT_EQ(s["sensors"].size(), 2u) << s["sensors"].dump();
  EXPECT_EQ(s["sensors"][0]["sensor"], "adcs");
  expect_vec_near(s["sensors"][0]["field_ut"], test::kAdcs.reading_ut(test::target_of("z180", 2)), "adcs latest");
  EXPECT_EQ(s["sensors"][0]["rate_hz"], 10.0);
  EXPECT_EQ(s["sensors"][1]["sensor"], "boom");
  expect_vec_near(s["sensors"][1]["field_ut"], test::kBoom.reading_ut(test::target_of("initial", 4)), "boom's last");
  EXPECT_EQ(s["sensors"][1]["rate_hz"], 20.0);
  expect_vec_near(s["sensor"]["field_ut"], test::kAdcs.reading_ut(test::target_of("z180", 2)), "the primary's");
  EXPECT_EQ(s["last_point"]["sensor"], "adcs");
}

// A one-sensor run's coverage is as it was, one entry per point, with the sensor's name added;
// an event that names no sensor (an engine's before sensors had names) is the one "sensor".
TEST(LiveState, AOneSensorRunHasOneEntryPerPointNamedSensor) {
  LiveServer server(ServerOptions{});
  LiveObserver observer(server);
  const test::SensorTruth one{"sensor", 1.0, Eigen::Vector3d(1.0, 1.0, 1.0)};
  for (long p = 0; p < 4; ++p) observer.on_point(test::point_event("initial", p, {one}, p + 1, 4));
  sequencer::PointEvent unnamed = test::point_event("z180", 0, {one}, 5, 5);
  unnamed.sensors.clear();
  observer.on_point(unnamed);
  const json s = state_of(server);
  ASSERT_EQ(s["coverage"].size(), 5u) << s["coverage"].dump();
  for (const json& c : s["coverage"]) {
    std::set<std::string> keys;
    for (auto it = c.begin(); it != c.end(); ++it) keys.insert(it.key());
    EXPECT_EQ(keys, (std::set<std::string>{"sweep", "sensor", "target_ut", "measured_ut"})) << c.dump();
    EXPECT_EQ(c["sensor"], "sensor");
  }
  expect_vec_near(s["coverage"][4]["measured_ut"], one.reading_ut(test::target_of("z180", 0)), "the unnamed point");
  ASSERT_EQ(s["sensors"].size(), 1u);
  EXPECT_EQ(s["sensors"][0]["sensor"], "sensor");
}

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
