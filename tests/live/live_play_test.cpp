// `helmcal play --live` as an operator uses it: the real executable plays a short profile on the
// built-in simulated lab, the event stream shows every update with its tracking error, a page
// that connects mid-playback gets the trace so far in its snapshot, and the trace is what
// playback.csv recorded.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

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

constexpr int kUpdates = 8;

// playback.csv's reference reading (columns 13-15) of each update, by update number.
std::map<long, std::array<double, 3>> recorded_reference_ut(const fs::path& csv) {
  std::map<long, std::array<double, 3>> out;
  std::istringstream in(read_text(csv));
  std::string line;
  std::getline(in, line);  // the header
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream cells(line);
    for (std::string c; std::getline(cells, c, ',');) f.push_back(c);
    if (f.size() < 16) continue;
    out[std::stol(f[0])] = {std::stod(f[13]), std::stod(f[14]), std::stod(f[15])};
  }
  return out;
}

TEST(LivePlay, TheStreamShowsEveryUpdateWithItsTrackingErrorAndALatePageGetsTheTraceSoFar) {
  TempDir dir("live-play");
  {
    std::ofstream profile(dir.path() / "profile.csv");
    profile << "t_s,bx_ut,by_ut,bz_ut\n";
    for (int i = 0; i < kUpdates; ++i) profile << 0.25 * i << "," << 10.0 * (i % 3) << "," << -5.0 * (i % 2) << ",5\n";
  }
  BackgroundProcess play({HELMCAL_BINARY, "play", (dir.path() / "profile.csv").string(), "--yes", "--live", "--out",
              (dir.path() / "run").string()},
             dir.path(), dir.path() / "play.log");
  const auto url = test::wait_for_url(play);
  ASSERT_TRUE(url) << play.output();
  test::EventStream stream(url->port);
  const auto snapshot = stream.next();
  ASSERT_TRUE(snapshot) << play.output();
  ASSERT_EQ((*snapshot)["type"], "snapshot");

  std::vector<json> updates;
  std::optional<json> late_snapshot;
  for (;;) {
    const auto e = stream.next(30s);
    ASSERT_TRUE(e) << "the stream ended before the playback's end\n" << play.output();
    if ((*e)["type"] == "playback") {
      updates.push_back(*e);
      // A page opened now: its snapshot must already hold the updates so far.
      if (updates.size() == 3) {
        test::EventStream late(url->port);
        late_snapshot = late.next();
      }
    }
    if ((*e)["type"] == "done") {
      EXPECT_EQ((*e)["state"], "done") << e->dump();
      break;
    }
  }
  EXPECT_EQ(play.wait(30s).code, 0) << play.output();

  ASSERT_EQ(updates.size(), static_cast<std::size_t>(kUpdates));
  double sum_sq = 0.0;
  for (std::size_t i = 0; i < updates.size(); ++i) {
    const json& p = updates[i]["playback"];
    EXPECT_EQ(p["updates_done"].get<long>(), static_cast<long>(i + 1));
    EXPECT_EQ(p["updates_total"].get<long>(), kUpdates);
    EXPECT_NEAR(p["t_s"].get<double>(), 0.25 * static_cast<double>(i), 1e-9);
    const double tracking = p["tracking_ut"].get<double>();
    // The simulated reference reads the field plus its offset (0.27 uT) and noise (0.01 uT), and
    // the Earth-field estimate has that offset in it: the coils track to well under 2 uT.
    EXPECT_TRUE(std::isfinite(tracking) && tracking >= 0.0 && tracking < 2.0) << tracking;
    sum_sq += tracking * tracking;
    EXPECT_NEAR(p["tracking_rms_ut"].get<double>(), std::sqrt(sum_sq / static_cast<double>(i + 1)), 1e-9);
    EXPECT_EQ(updates[i]["trace"]["update"].get<long>(), static_cast<long>(i));
  }

  ASSERT_TRUE(late_snapshot) << "no snapshot for the page opened mid-playback";
  const json& trace = (*late_snapshot)["playback_trace"];
  ASSERT_GE(trace.size(), 3u) << late_snapshot->dump();
  EXPECT_GE((*late_snapshot)["playback"]["updates_done"].get<long>(), 3);

  // The trace is what the run folder recorded, update by update (playback.csv keeps 5 decimals).
  const auto recorded = recorded_reference_ut(dir.path() / "run" / "playback.csv");
  ASSERT_EQ(recorded.size(), static_cast<std::size_t>(kUpdates));
  for (const json& u : updates) {
    const long n = u["trace"]["update"].get<long>();
    ASSERT_TRUE(recorded.count(n)) << n;
    for (int axis = 0; axis < 3; ++axis) {
      EXPECT_NEAR(u["trace"]["reference_ut"][axis].get<double>(), recorded.at(n)[static_cast<std::size_t>(axis)], 1e-5)
          << "update " << n << " axis " << axis;
    }
  }
}

}  // namespace
}  // namespace helmcal::live
