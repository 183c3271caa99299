// helmcal-flush-soak: flush the sensor's input, read one sample, again and again, through the
// project's driver (Hmc5883lBridge) and one serial backend, and report how long each read took.
// A read longer than twice the sample period is a silence. A stall canary (stall_canary.hpp), a
// thread of this process that every 1 ms wakes on the same clock and sends a byte through a pty of
// its own, tells the machine's stalls from the line's: a slow read during which the canary was
// overdue (late to wake, or its byte late out of the pty) for at least the read's excess over two
// periods would not have been slow without the stall, and is reported as the machine's; on the
// simulated bridge, so is one that the simulator's own tick, run late, made slow (LateTicks). The
// program exits 1 if there was a timeout or a slow read that was not the machine's.
//   helmcal-flush-soak --device sim|avr --backend asio|serialport [--cycles N] [--rate-hz R]
//                      [--drain-ms D] [--idle-ms I] [--seed S] [--select flush|after]
// sim: the simulated bridge (hardware/sim/sim_sensor) on a pty, R up to 1000 Hz (default 1000).
// avr: the bridge firmware in simavr (hardware/sim_avr), at the chip's fastest rate, 75 Hz.
// Each cycle: read for D ms with short timeouts, as playback does between updates (default 0),
// wait a random 0..I ms (default one period, so the flush falls at every phase of the stream),
// flush, read (--select flush, the default); or, instead of the flush and the read, take the first
// sample whose line began after that moment (--select after: Magnetometer::read_after, what sweeps
// and playback do). libserialport cannot open a pty by itself: pty_shim.cpp lets it (scripts/flush-soak.sh).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>

#include "common/clock.hpp"
#include "hardware/hardware_error.hpp"
#include "hardware/serial/hmc5883l_bridge.hpp"
#include "hardware/sim/sim_sensor.hpp"
#include "hardware/sim/world.hpp"
#include "hardware/sim_avr/emulated_bridge.hpp"
#include "stall_canary.hpp"

namespace {

using namespace std::chrono;
using helmcal::hardware::HardwareError;

struct Options {
  std::string device = "sim";
  std::string backend = "asio";
  long cycles = 10000;
  double rate_hz = 0;  // 0: the device's default for the soak
  double drain_ms = 0;
  double idle_ms = -1;  // < 0: one period
  unsigned seed = 1;
  std::string select = "flush";
};

int usage(const std::string& why) {
  fmt::print(stderr,
             "helmcal-flush-soak: {}\nusage: helmcal-flush-soak --device sim|avr --backend asio|serialport "
             "[--cycles N] [--rate-hz R] [--drain-ms D] [--idle-ms I] [--seed S] [--select flush|after]\n",
             why);
  return 2;
}

double ms_between(steady_clock::time_point a, steady_clock::time_point b) {
  return duration<double, std::milli>(b - a).count();
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) return usage("'" + a + "' needs a value");
    const std::string v = argv[++i];
    if (a == "--device") o.device = v;
    else if (a == "--backend") o.backend = v;
    else if (a == "--cycles") o.cycles = std::atol(v.c_str());
    else if (a == "--rate-hz") o.rate_hz = std::atof(v.c_str());
    else if (a == "--drain-ms") o.drain_ms = std::atof(v.c_str());
    else if (a == "--idle-ms") o.idle_ms = std::atof(v.c_str());
    else if (a == "--seed") o.seed = static_cast<unsigned>(std::atol(v.c_str()));
    else if (a == "--select") o.select = v;
    else return usage("unknown argument '" + a + "'");
  }
  if (o.device != "sim" && o.device != "avr") return usage("--device " + o.device + ": use sim or avr");
  if (o.backend != "asio" && o.backend != "serialport") return usage("--backend " + o.backend + ": use asio or serialport");
  if (o.cycles <= 0) return usage("--cycles must be positive");
  if (o.select != "flush" && o.select != "after") return usage("--select " + o.select + ": use flush or after");
  // The firmware takes only the chip's rates (datasheet Table 5), of which 75 Hz is the fastest.
  if (o.rate_hz <= 0) o.rate_hz = o.device == "avr" ? 75.0 : 1000.0;
  const double period_ms = 1000.0 / o.rate_hz;
  if (o.idle_ms < 0) o.idle_ms = period_ms;

  helmcal::sim::World world({});
  helmcal::soak::LateTicks late_ticks(500us);
  std::unique_ptr<helmcal::sim::SimSensorDevice> sim;
  std::unique_ptr<helmcal::sim_avr::EmulatedBridge> avr;
  std::string path;
  if (o.device == "sim") {
    helmcal::sim::SimSensorConfig c;
    c.rate_hz = o.rate_hz;
    sim = std::make_unique<helmcal::sim::SimSensorDevice>(world, c);
    sim->observe_ticks([&late_ticks](auto due, auto ran) { late_ticks.record(due, ran); });
    sim->start();
    path = sim->path();
  } else {
    helmcal::sim_avr::EmulatedBridgeConfig c;
    c.elf_path = helmcal::sim_avr::built_firmware_elf();
    avr = std::make_unique<helmcal::sim_avr::EmulatedBridge>(c);
    avr->start();
    path = avr->path();
  }

  helmcal::hardware::SensorConfig dc;
  dc.serial.path = path;
  dc.serial.backend = o.backend;
  dc.rate_hz = o.rate_hz;
  dc.open_timeout = 5000ms;
  dc.command_timeout = 1000ms;
  helmcal::hardware::Hmc5883lBridge sensor(dc);
  try {
    sensor.open();
  } catch (const HardwareError& e) {
    fmt::print(stderr, "helmcal-flush-soak: {}\n", e.what());
    return 1;
  }

  const milliseconds timeout(2000);  // the procedures' sample timeout
  std::mt19937 rng(o.seed);
  std::uniform_real_distribution<double> idle(0.0, o.idle_ms);
  std::vector<double> latency_ms;
  latency_ms.reserve(static_cast<std::size_t>(o.cycles));
  long silences = 0;
  long machine_silences = 0;  // of the silences, those the canary's stall explains
  long wake_silences = 0;     // of those, the ones its late wakes alone explain
  long tick_silences = 0;     // of those, the ones the simulator's late ticks explain and the canary does not
  double worst_line_ms = 0;    // the worst read that was not the machine's
  long timeouts = 0;
  const helmcal::soak::StallCanary canary(1ms, 500us);
  const auto soak_start = steady_clock::now();
  for (long k = 0; k < o.cycles; ++k) {
    if (o.drain_ms > 0) {
      const auto stop = steady_clock::now() + duration_cast<steady_clock::duration>(duration<double, std::milli>(o.drain_ms));
      while (true) {
        const auto left = duration_cast<milliseconds>(stop - steady_clock::now());
        if (left < 1ms) break;
        try {
          sensor.read(std::min(left, timeout));
        } catch (const HardwareError&) {
          break;
        }
      }
    }
    std::this_thread::sleep_for(duration<double, std::milli>(idle(rng)));
    const auto t0 = steady_clock::now();
    try {
      if (o.select == "flush") {
        sensor.flush();
        sensor.read(timeout);
      } else {
        sensor.read_after(helmcal::real_clock().now(), timeout);
      }
    } catch (const HardwareError& e) {
      ++timeouts;
      fmt::print(stderr, "cycle {}: {}\n", k, e.what());
    }
    const auto t1 = steady_clock::now();
    const double ms = ms_between(t0, t1);
    latency_ms.push_back(ms);
    bool machines = false;
    if (ms > 2 * period_ms) {
      ++silences;
      const double overdue_ms = canary.overdue_within(t0, t1).count();
      const double waking_ms = canary.overdue_waking_within(t0, t1).count();
      // The larger of the two stalls, not their sum: they may be one stall seen twice.
      const double tick_ms = late_ticks.overdue_within(t0, t1).count();
      const bool canarys = helmcal::soak::slow_because_of_the_machine(ms, overdue_ms, 2 * period_ms);
      machines = helmcal::soak::slow_because_of_the_machine(ms, std::max(overdue_ms, tick_ms), 2 * period_ms);
      if (machines) ++machine_silences;
      if (machines && !canarys) ++tick_silences;
      if (helmcal::soak::slow_because_of_the_machine(ms, waking_ms, 2 * period_ms)) ++wake_silences;
      fmt::print(stderr,
                 "cycle {}: read took {:.1f} ms (period {:.2f} ms), canary overdue {:.1f} ms in it ({:.1f} of it late to "
                 "wake), the simulator's ticks {:.1f} ms: {}\n",
                 k, ms, period_ms, overdue_ms, waking_ms, tick_ms, machines ? "the machine's" : "the line's");
    }
    if (!machines) worst_line_ms = std::max(worst_line_ms, ms);
  }
  const double soak_s = ms_between(soak_start, steady_clock::now()) / 1000.0;
  std::vector<double> sorted = latency_ms;
  std::sort(sorted.begin(), sorted.end());
  const auto at = [&](double q) { return sorted[static_cast<std::size_t>(q * static_cast<double>(sorted.size() - 1))]; };
  double sum = 0;
  for (double v : latency_ms) sum += v;
  const auto stats = sensor.stats();
  fmt::print(
      "device {} backend {} select {} rate {:g} Hz (period {:.2f} ms): {} cycles in {:.0f} s, {} over 2 periods, {} timeouts; "
      "{}-to-sample ms: mean {:.2f}, median {:.2f}, p99 {:.2f}, max {:.2f} ({:.2f} periods); garbage lines {}\n",
      o.device, o.backend, o.select, o.rate_hz, period_ms, o.cycles, soak_s, silences, timeouts, o.select == "flush" ? "flush" : "moment",
      sum / static_cast<double>(sorted.size()),
      at(0.5), at(0.99), sorted.back(), sorted.back() / period_ms, stats.garbage_lines);
  fmt::print(
      "  of the {} over 2 periods: {} the machine's (the canary or the simulator's tick overdue for the excess; {} by the "
      "canary's late wakes alone, {} by the simulator's late ticks and not the canary), {} the line's; worst read not the "
      "machine's {:.2f} ms ({:.2f} periods); canary{}: {} ticks over 0.5 ms late, worst wake {:.1f} ms late, worst byte "
      "through its pty {:.1f} ms; simulator: {} ticks over 0.5 ms late, worst {:.1f} ms\n",
      silences, machine_silences, wake_silences, tick_silences, silences - machine_silences, worst_line_ms,
      worst_line_ms / period_ms, canary.has_pty() ? "" : " (no pty: wakes only)", canary.stalls(),
      canary.worst_wake().count(), canary.worst_pty().count(), late_ticks.count(), late_ticks.worst().count());
  sensor.close();
  return silences == machine_silences && timeouts == 0 ? 0 : 1;
}
