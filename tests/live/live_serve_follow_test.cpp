// `helmcal serve RUN_DIR` beside a run in another process: the page's /state follows the run as
// its journal grows, point by point, to the end.
#include <gtest/gtest.h>

#include <thread>
#include <vector>

#include "tests/live/http_client.hpp"
#include "tests/live/live_url.hpp"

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

}  // namespace
}  // namespace helmcal::live
