// The live server in process: the token guard, the event stream's order, and that a client that
// stops reading neither stalls publishing nor costs the other clients an event.
#include <gtest/gtest.h>

#include <atomic>
#include <set>

#include "common/error.hpp"
#include "live/live_address.hpp"
#include "live/live_server.hpp"
#include "live/token.hpp"
#include "tests/live/http_client.hpp"

namespace helmcal::live {
namespace {

using nlohmann::json;

struct Server {
  std::atomic<int> controls{0};
  std::string token = make_token();
  std::unique_ptr<LiveServer> server;
  explicit Server(std::size_t client_queue = 512) {
    ServerOptions o;
    o.token = token;
    o.client_queue = client_queue;
    o.control = [this](const std::string& action) -> ControlResult {
      ++controls;
      return {200, "did " + action};
    };
    server = std::make_unique<LiveServer>(o);
  }
};

TEST(LiveToken, Is128RandomBitsAsHex) {
  const std::string a = make_token(), b = make_token();
  EXPECT_EQ(a.size(), 32u);
  EXPECT_EQ(a.find_first_not_of("0123456789abcdef"), std::string::npos) << a;
  EXPECT_NE(a, b);
  EXPECT_TRUE(token_matches(a, a));
  EXPECT_FALSE(token_matches(a, b));
  EXPECT_FALSE(token_matches(a, ""));
}

TEST(LiveAddress, LoopbackByDefaultAndClearMessagesForBadText) {
  const LiveAddress d = parse_live_address(kDefaultLiveAddress);
  EXPECT_EQ(d.host, "127.0.0.1");
  EXPECT_EQ(d.port, 0);
  EXPECT_TRUE(d.loopback);
  EXPECT_FALSE(parse_live_address("0.0.0.0:8080").loopback);
  EXPECT_TRUE(parse_live_address("[::1]:8080").loopback);
  EXPECT_THROW(parse_live_address("localhost"), InputError);
  EXPECT_THROW(parse_live_address("127.0.0.1:99999"), InputError);
  EXPECT_THROW(parse_live_address("lab-pc:8080"), InputError);
}

TEST(LiveServer, ControlWithoutTheTokenIs403AndChangesNothing) {
  Server s;
  const unsigned short port = s.server->port();
  EXPECT_EQ(test::control(port, "abort", "").status, 403);
  EXPECT_EQ(test::control(port, "abort", std::string(32, '0')).status, 403);
  EXPECT_EQ(s.controls.load(), 0);
  const test::HttpReply ok = test::control(port, "pause", s.token);
  EXPECT_EQ(ok.status, 200) << ok.body;
  EXPECT_EQ(json::parse(ok.body)["message"], "did pause");
  EXPECT_EQ(test::control(port, "explode", s.token).status, 400);
  EXPECT_EQ(test::http_request(port, "GET", "/control").status, 405);
  EXPECT_EQ(s.controls.load(), 1);
}

TEST(LiveServer, ServesThePageAndTheSnapshot) {
  Server s;
  const test::HttpReply page = test::http_request(s.server->port(), "GET", "/");
  EXPECT_EQ(page.status, 200);
  EXPECT_NE(page.body.find("/page.js"), std::string::npos);
  EXPECT_EQ(test::http_request(s.server->port(), "GET", "/page.js").status, 200);
  s.server->publish({{"type", "step"}, {"step", 3}, {"steps", 12}, {"step_name", "sweep z180"}});
  s.server->flush(std::chrono::seconds(5));
  const json state = json::parse(test::http_request(s.server->port(), "GET", "/state").body);
  for (const char* key : {"state", "step", "steps", "step_name", "points_done", "points_total", "sweep", "eta_s",
                          "supply", "sensor", "reference", "earth_field", "preview"}) {
    EXPECT_TRUE(state.contains(key)) << key;
  }
  EXPECT_EQ(state["step_name"], "sweep z180");
  EXPECT_EQ(test::http_request(s.server->port(), "GET", "/run/../../etc/passwd").status, 404);
}

TEST(LiveServer, EventsArriveInOrderAfterASnapshot) {
  Server s;
  test::EventStream stream(s.server->port());
  const auto first = stream.next();
  ASSERT_TRUE(first);
  EXPECT_EQ((*first)["type"], "snapshot");
  for (int i = 1; i <= 50; ++i) s.server->publish({{"type", "point"}, {"points_done", i}, {"points_total", 50}});
  long seq = (*first)["seq"].get<long>();
  for (int i = 1; i <= 50; ++i) {
    const auto e = stream.next();
    ASSERT_TRUE(e) << "event " << i;
    EXPECT_EQ((*e)["seq"].get<long>(), ++seq);
    EXPECT_EQ((*e)["points_done"].get<int>(), i);
  }
}

TEST(LiveServer, AClientThatStopsReadingLosesEventsNobodyElseDoes) {
  Server s(/*client_queue=*/64);
  test::EventStream stalled(s.server->port(), /*receive_buffer_bytes=*/1024);   // never read below
  test::EventStream reader(s.server->port());
  ASSERT_TRUE(reader.next());   // the snapshot: both streams are registered once it arrives
  const std::string line(2000, 'x');
  constexpr int kEvents = 4000;   // 8 MB: far beyond what the stalled socket and the kernel buffer
  for (int i = 1; i <= kEvents; ++i) {
    s.server->publish({{"type", "log"}, {"log", {{"level", "info"}, {"line", line}}}, {"n", i}});
    if (i % 32 == 0) {   // the reader keeps up (bursts within its queue); publishing never waited
      for (int k = 0; k < 32; ++k) {
        const auto e = reader.next();
        ASSERT_TRUE(e) << "event " << i - 32 + k + 1;
        ASSERT_EQ((*e)["n"].get<int>(), i - 32 + k + 1);
      }
    }
  }
  EXPECT_GT(s.server->stats().client_dropped, 0) << "the stalled client lost nothing: the test did not stall it";
  EXPECT_EQ(s.server->stats().inbox_dropped, 0);
}

}  // namespace
}  // namespace helmcal::live
