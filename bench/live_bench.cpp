// What the live view costs the sequencer, and how late its events reach a browser.
//   cmake --build build --target live_bench && build/bench/live_bench
// BM_PointEventThreeClients: the sequencer thread's cost of one point's event (LiveObserver::
// on_point: the JSON object and the hand-over to the server) with three event streams open and
// reading. BM_EventLatency: from publish (the point is on disk) to the event parsed by a client,
// one event a millisecond; counters give the median and the largest, in ms.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <atomic>
#include <thread>
#include <vector>

#include "live/live_observer.hpp"
#include "live/live_server.hpp"
#include "tests/live/http_client.hpp"

namespace {

using namespace helmcal;

double now_ms() {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

sequencer::PointEvent a_point(long n) {
  sequencer::PointEvent e;
  e.sweep = "z180";
  e.point = n;
  e.points_done = n;
  e.points_total = 1000000;
  e.target_sensor_ut = hardware::Vec3(10, -20, 55);
  e.measured_ut = hardware::Vec3(10.1, -19.9, 55.2);
  e.set_a = hardware::Vec3(0.1, 0.2, -0.3);
  e.readback_a = e.set_a;
  e.sensor_rate_hz = 75;
  return e;
}

void BM_PointEventThreeClients(benchmark::State& state) {
  live::ServerOptions o;
  o.token = "bench";
  live::LiveServer server(o);
  live::LiveObserver observer(server);
  std::atomic<bool> stop{false};
  std::vector<std::thread> clients;
  for (int i = 0; i < 3; ++i) {
    clients.emplace_back([&] {
      test::EventStream s(server.port());
      while (!stop) s.next(std::chrono::milliseconds(50));
    });
  }
  while (server.stats().clients < 3) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  long n = 0;
  for (auto _ : state) observer.on_point(a_point(++n));
  server.flush(std::chrono::seconds(5));
  state.counters["client_dropped"] = static_cast<double>(server.stats().client_dropped);
  state.counters["inbox_dropped"] = static_cast<double>(server.stats().inbox_dropped);
  stop = true;
  for (auto& c : clients) c.join();
}
BENCHMARK(BM_PointEventThreeClients)->Unit(benchmark::kMicrosecond);

void BM_EventLatency(benchmark::State& state) {
  live::ServerOptions o;
  o.token = "bench";
  live::LiveServer server(o);
  test::EventStream stream(server.port());
  stream.next();   // the snapshot
  std::vector<double> late_ms;
  for (auto _ : state) {
    late_ms.clear();
    for (int i = 0; i < 200; ++i) {
      server.publish({{"type", "point"}, {"sent_ms", now_ms()}});
      const auto e = stream.next(std::chrono::seconds(5));
      if (!e) state.SkipWithError("no event");
      late_ms.push_back(now_ms() - (*e)["sent_ms"].get<double>());
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }
  std::sort(late_ms.begin(), late_ms.end());
  state.counters["median_ms"] = late_ms[late_ms.size() / 2];
  state.counters["max_ms"] = late_ms.back();
}
BENCHMARK(BM_EventLatency)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
