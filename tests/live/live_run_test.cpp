// `helmcal run --live` as an operator uses it: the real executable, a dry run followed over the
// event stream, and Pause/Abort from /control checked on the simulated supply with Debian's
// mbpoll (a foreign Modbus client), against a `helmcal simulate` process.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <regex>
#include <set>
#include <thread>

#include "support/eventually.hpp"
#include "tests/live/http_client.hpp"
#include "tests/live/live_url.hpp"
#include "tests/support/subprocess.hpp"

namespace helmcal::live {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using nlohmann::json;
using test_support::BackgroundProcess;
using test_support::read_text;
using test_support::TempDir;

using test::wait_for_url;

// Every file of the run folder, read whole: the token must be in none of them.
void expect_token_nowhere(const fs::path& dir, const std::string& token) {
  for (const auto& f : fs::recursive_directory_iterator(dir)) {
    if (!f.is_regular_file()) continue;
    EXPECT_EQ(read_text(f.path()).find(token), std::string::npos) << f.path() << " holds the token";
  }
}

TEST(LiveRun, AnEventStreamFollowsADryRunPointByPointToTheEndBesideAStalledOne) {
  TempDir dir("live-run");
  BackgroundProcess run({HELMCAL_BINARY, "run", std::string(HELMCAL_SOURCE_DIR) + "/procedures/quick-check.yaml", "--yes",
             "--live", "--out", (dir.path() / "run").string()},
            dir.path(), dir.path() / "run.log");
  const auto url = wait_for_url(run);
  ASSERT_TRUE(url) << run.output();
  // A browser that stops reading (a 1 KiB receive buffer, never read): the run must not notice.
  test::EventStream stalled(url->port, 1024);
  test::EventStream stream(url->port);
  const auto snapshot = stream.next();
  ASSERT_TRUE(snapshot) << run.output();
  ASSERT_EQ((*snapshot)["type"], "snapshot");
  long seq = (*snapshot)["seq"].get<long>();
  long points_done = (*snapshot)["points_done"].get<long>();
  long points_total = (*snapshot)["points_total"].get<long>();
  std::set<std::string> types;
  json last;
  for (;;) {
    const auto e = stream.next(30s);
    ASSERT_TRUE(e) << "the stream ended before the run's end\n" << run.output();
    EXPECT_EQ((*e)["seq"].get<long>(), ++seq) << "an event was lost or came out of order";
    types.insert((*e)["type"].get<std::string>());
    if ((*e)["type"] == "point") {
      EXPECT_EQ((*e)["points_done"].get<long>(), ++points_done);
      points_total = (*e)["points_total"].get<long>();
      EXPECT_LE(points_done, points_total);
    }
    if ((*e)["type"] == "done") {
      last = *e;
      break;
    }
  }
  EXPECT_EQ(points_total, 96);
  EXPECT_EQ(points_done, points_total);
  EXPECT_EQ(last["state"], "done");
  EXPECT_EQ(last["report"], "/run/report.html");
  for (const char* t : {"state", "step", "point", "preview", "log", "done", "earth_field"}) {
    EXPECT_TRUE(types.count(t)) << "no " << t << " event";
  }
  EXPECT_EQ(run.wait(30s).code, 0) << run.output();
  expect_token_nowhere(dir.path() / "run", url->token);
}

bool have_mbpoll() { return std::system("command -v mbpoll >/dev/null 2>&1") == 0; }

// Holding 0-2 (setpoints, counts) and 3 (output enable) of the simulated supply, read by mbpoll
// (config/presets/simulated-supply.yaml).
std::array<int, 4> supply_holding(int modbus_port) {
  const std::string cmd = "timeout 20 mbpoll -m tcp -a 1 -0 -1 -o 1 -t 4 -r 0 -c 4 -p " + std::to_string(modbus_port) +
                          " 127.0.0.1";
  const std::string out = test_support::run_shell(cmd).output;
  std::array<int, 4> v{-1, -1, -1, -1};
  for (int i = 0; i < 4; ++i) {
    std::smatch m;
    const std::regex re("\\[" + std::to_string(i) + "\\]:\\s*(-?\\d+)");
    if (std::regex_search(out, m, re)) v[static_cast<std::size_t>(i)] = std::stoi(m[1]);
  }
  return v;
}

// Reads events until one of `type` with state `state` (or the stream ends).
bool wait_for_state(test::EventStream& stream, const std::string& state) {
  for (auto e = stream.next(30s); e; e = stream.next(30s)) {
    if (e->value("state", "") == state && ((*e)["type"] == "state" || (*e)["type"] == "done")) return true;
  }
  return false;
}

TEST(LiveRun, PauseAndAbortFromThePageLeaveTheSupplyAtZeroWithOutputsOff) {
  if (!have_mbpoll()) GTEST_SKIP() << "mbpoll is not on PATH (Debian: apt-get install mbpoll)";
  TempDir dir("live-control");
  BackgroundProcess simulator({HELMCAL_BINARY, "simulate", "--write-config", (dir.path() / "lab.yaml").string(), "--endpoints",
                   (dir.path() / "endpoints.json").string()},
                  dir.path(), dir.path() / "simulate.log");
  ASSERT_TRUE(helmcal::testing::eventually(
      [&] { return fs::exists(dir.path() / "endpoints.json") && fs::exists(dir.path() / "lab.yaml"); }, 20s))
      << simulator.output();
  const std::string modbus = json::parse(read_text(dir.path() / "endpoints.json")).at("modbus").get<std::string>();
  const int modbus_port = std::stoi(modbus.substr(modbus.rfind(':') + 1));

  BackgroundProcess run({HELMCAL_BINARY, "run", std::string(HELMCAL_SOURCE_DIR) + "/procedures/quick-check.yaml", "--config",
             (dir.path() / "lab.yaml").string(), "--yes", "--live", "--out", (dir.path() / "run").string()},
            dir.path(), dir.path() / "run.log");
  const auto url = wait_for_url(run);
  ASSERT_TRUE(url) << run.output();
  test::EventStream stream(url->port);
  int points = 0;
  for (auto e = stream.next(30s); e && points < 3; e = stream.next(30s)) {
    if ((*e)["type"] == "point") ++points;
  }
  ASSERT_EQ(points, 3) << run.output();

  const test::HttpReply pause = test::control(url->port, "pause", url->token);
  EXPECT_EQ(pause.status, 200) << pause.body;
  ASSERT_TRUE(wait_for_state(stream, "paused")) << run.output();
  EXPECT_EQ(supply_holding(modbus_port), (std::array<int, 4>{0, 0, 0, 0})) << "paused: setpoints and outputs";

  // Without the token: refused, and the run stays paused.
  EXPECT_EQ(test::control(url->port, "abort", "").status, 403);
  EXPECT_EQ(test::control(url->port, "resume", "").status, 403);
  std::this_thread::sleep_for(200ms);   // had the refused abort acted, the run would be ending now
  EXPECT_EQ(json::parse(test::http_request(url->port, "GET", "/state").body)["state"], "paused");
  EXPECT_FALSE(run.exited());

  EXPECT_EQ(test::control(url->port, "resume", url->token).status, 200);
  ASSERT_TRUE(wait_for_state(stream, "running")) << run.output();
  EXPECT_EQ(test::control(url->port, "abort", url->token).status, 200);
  ASSERT_TRUE(wait_for_state(stream, "aborted")) << run.output();
  EXPECT_EQ(run.wait(30s).code, 1) << run.output();
  EXPECT_EQ(supply_holding(modbus_port), (std::array<int, 4>{0, 0, 0, 0})) << "aborted: setpoints and outputs";
  simulator.signal(SIGINT);
  simulator.wait(10s);
}

}  // namespace
}  // namespace helmcal::live
