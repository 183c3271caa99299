// `helmcal serve RUN_DIR` beside a run in another process: the page's /state follows the run as
// its journal grows, point by point, to the end; a run of two sensors gives each its coverage.
#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <map>
#include <thread>
#include <vector>

#include "runfolder/journal_records.hpp"
#include "tests/live/http_client.hpp"
#include "tests/live/live_url.hpp"
#include "tests/live/two_sensors.hpp"

namespace helmcal::live {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using nlohmann::json;
using test_support::BackgroundProcess;
using test_support::TempDir;

TEST(LiveServe, FollowsARunInAnotherProcessMidWayToItsEnd) {
  TempDir dir("live-serve-follow");
  const fs::path run_dir = dir.path() / "run";
  BackgroundProcess run({HELMCAL_BINARY, "run", std::string(HELMCAL_SOURCE_DIR) + "/procedures/quick-check.yaml", "--yes", "--out",
             run_dir.string()},
            dir.path(), dir.path() / "run.log");
  ASSERT_TRUE(helmcal::testing::eventually([&] { return fs::exists(run_dir / "journal.jsonl"); }, 30s)) << run.output();
  BackgroundProcess serve({HELMCAL_BINARY, "serve", run_dir.string()}, dir.path(), dir.path() / "serve.log");
  const auto url = test::wait_for_url(serve);
  ASSERT_TRUE(url) << serve.output();
  // /state every 100 ms until the run's end shows (the follower reads the files every 200 ms).
  std::vector<long> seen;
  std::string state;
  const auto deadline = std::chrono::steady_clock::now() + 60s;
  while (state != "done" && std::chrono::steady_clock::now() < deadline) {
    const json s = json::parse(test::http_request(url->port, "GET", "/state").body);
    state = s.value("state", "");
    const long done = s.value("points_done", 0L);
    if (seen.empty() || seen.back() != done) seen.push_back(done);
    std::this_thread::sleep_for(100ms);
  }
  ASSERT_EQ(state, "done") << serve.output();
  EXPECT_EQ(run.wait(30s).code, 0) << run.output();
  ASSERT_FALSE(seen.empty());
  EXPECT_EQ(seen.back(), 96);
  for (std::size_t i = 1; i < seen.size(); ++i) EXPECT_GT(seen[i], seen[i - 1]) << "points_done went back";
  long mid_way = 0;
  for (const long n : seen) mid_way += (n > 0 && n < 96) ? 1 : 0;
  // The run takes seconds of points (about 90 ms each): the page must have shown it part-way
  // several times, not only at its end.
  EXPECT_GE(mid_way, 3) << "serve saw the run only at its end";
  serve.signal(SIGINT);
  EXPECT_EQ(serve.wait(10s).code, 0) << serve.output();
}

// The files of a two-sensor campaign as the sweep writes them (each point's record carries both
// sensors' rows, the csv gets them too), written here in two goes: serve must follow the first
// sweep, then the second, where the optional boom sensor was left out.
class TwoSensorRun {
 public:
  explicit TwoSensorRun(const fs::path& dir) : dir_(dir) {
    fs::create_directories(dir_);
    std::ofstream(dir_ / "procedure.yaml") << "metadata: {name: two-sensors}\n"
                                              "sensors: {adcs: {}, boom: {optional: true}}\n"
                                              "steps:\n"
                                              "  - earth_field: {current_a: 0.5, samples: 4, settle_s: 0.0}\n"
                                              "  - sweep: {orientation: initial, points: 6, samples: 3, settle_s: 0}\n"
                                              "  - prompt: {message: \"Turn it 180 deg about z\", orientation: z180}\n"
                                              "  - sweep: {orientation: z180, points: 4, samples: 3, settle_s: 0}\n";
    std::ofstream(dir_ / "measurements.csv") << runfolder::measurements_header({{"procedure", "two-sensors"}});
    append(runfolder::StartRecord{"0", "0", false, "T", 0});
    runfolder::StepDoneRecord earth;
    earth.step = 0;
    earth.kind = "earth_field";
    earth.earth_field_ut = Eigen::Vector3d(17.0, 0.5, 42.0);
    append(earth);
  }
  void sweep(int step, const std::string& orientation, long points, const std::vector<test::SensorTruth>& sensors) {
    for (long p = 0; p < points; ++p) {
      const std::string rows = runfolder::to_csv(test::point_rows(orientation, p, sensors));
      std::ofstream(dir_ / "measurements.csv", std::ios::app) << rows;
      append(runfolder::PointRecord{step, orientation, p, fs::file_size(dir_ / "measurements.csv"), rows});
    }
    step_done(step, "sweep");
  }
  void step_done(int step, const std::string& kind) {
    runfolder::StepDoneRecord done;
    done.step = step;
    done.kind = kind;
    append(done);
  }
  void end() { append(runfolder::EndRecord{"done", "", "T"}); }

 private:
  void append(const runfolder::JournalRecord& r) {
    std::ofstream(dir_ / "journal.jsonl", std::ios::app) << runfolder::to_json(r).dump() << "\n";
  }
  fs::path dir_;
};

json state_when(unsigned short port, const std::function<bool(const json&)>& ready) {
  json s;
  helmcal::testing::eventually(
      [&] {
        s = json::parse(test::http_request(port, "GET", "/state").body);
        return ready(s);
      },
      30s);
  return s;
}

TEST(LiveServe, AFollowedRunOfTwoSensorsGivesEachSensorItsCoverage) {
  TempDir dir("live-serve-two");
  const fs::path run_dir = dir.path() / "run";
  TwoSensorRun run(run_dir);
  run.sweep(1, "initial", 6, {test::kAdcs, test::kBoom});
  BackgroundProcess serve({HELMCAL_BINARY, "serve", run_dir.string()}, dir.path(), dir.path() / "serve.log");
  const auto url = test::wait_for_url(serve);
  ASSERT_TRUE(url) << serve.output();
  const json first = state_when(url->port, [](const json& s) { return s.value("points_done", 0L) == 6; });
  EXPECT_EQ(first.value("points_done", 0L), 6) << first.dump();
  EXPECT_EQ(first["coverage"].size(), 12u) << "one entry per sensor per point";
  run.step_done(2, "prompt");
  run.sweep(3, "z180", 4, {test::kAdcs});
  run.end();
  const json s = state_when(url->port, [](const json& st) { return st.value("state", "") == "done"; });
  ASSERT_EQ(s.value("state", ""), "done") << s.dump();
  EXPECT_EQ(s.value("points_done", 0L), 10);

  std::map<std::string, std::map<std::string, long>> per_sweep;
  for (const json& c : s["coverage"]) {
    const std::string sensor = c.value("sensor", ""), sweep = c.value("sweep", "");
    const long point = per_sweep[sensor][sweep]++;
    const Eigen::Vector3d target = test::target_of(sweep, point);
    const Eigen::Vector3d expected = (sensor == "adcs" ? test::kAdcs : test::kBoom).reading_ut(target);
    ASSERT_TRUE(c["measured_ut"].is_array()) << c.dump();
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(c["measured_ut"][k].get<double>(), expected(k), 1e-9) << sensor << " " << sweep << " " << point
                                                                         << ": not the mean of its valid samples";
    }
  }
  EXPECT_EQ(per_sweep, (std::map<std::string, std::map<std::string, long>>{{"adcs", {{"initial", 6}, {"z180", 4}}},
                                                                            {"boom", {{"initial", 6}}}}));
  ASSERT_EQ(s["sensors"].size(), 2u) << s["sensors"].dump();
  EXPECT_EQ(s["sensors"][0]["sensor"], "adcs");
  EXPECT_EQ(s["sensors"][1]["sensor"], "boom");
  EXPECT_NEAR(s["sensors"][1]["field_ut"][2].get<double>(), test::kBoom.reading_ut(test::target_of("initial", 5))(2), 1e-9);
  EXPECT_EQ(s["preview"].value("sensor", ""), "adcs") << "the preview fits the primary's rows";
  EXPECT_EQ(s["preview"].value("points", 0L), 10) << s["preview"].dump();
  serve.signal(SIGINT);
  EXPECT_EQ(serve.wait(10s).code, 0) << serve.output();
}

}  // namespace
}  // namespace helmcal::live
