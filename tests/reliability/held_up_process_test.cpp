// A wait for a sample that this process sleeps through is not the stream's silence
// (hardware/serial/deadline.hpp). With the simulated device in the same process, as in every dry
// run, stopping the process stops the device too; when both run again the reader used to find its
// deadline passed before the device had written, and reported a flowing stream as stalled.
//
// Each test forks a child that runs a simulated device and its driver, as helmcal does. In each
// read the child stops itself (the whole process, the device with it) 20 ms into the wait for the
// next sample, and the parent lets it go on after longer than the read's timeout. The child
// reports every read: a sample and how long the read took, or the driver's timeout message.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "common/clock.hpp"
#include "hardware/hardware_error.hpp"
#include "hardware/serial/hmc5883l_bridge.hpp"
#include "hardware/serial/reference_magnetometer.hpp"
#include "hardware/sim/sim_reference.hpp"
#include "hardware/sim/sim_sensor.hpp"
#include "hardware/sim/world.hpp"

namespace helmcal::test {
namespace held_up {

using namespace std::chrono_literals;

// On the old deadline most such reads timed out, not all (the simulator, stopped with the reader,
// writes as soon as it runs again and sometimes beats the reader's check), so five.
constexpr int kReads = 5;
constexpr auto kTimeout = 1000ms;
constexpr auto kHeldFor = 1500ms;  // longer than the timeout: the whole wait is slept through
// The first reads after opening wait for the device's discarded samples at the new settings, and
// after a stop the simulator sends the ticks it missed at once: a fresh sample may take longer.
constexpr auto kWarmUpTimeout = 3000ms;
// Slow, so that the stop 20 ms into a wait comes long before the next sample (500 ms away).
constexpr double kRateHz = 2;
constexpr auto kStopAfter = 20ms;
constexpr auto kSteadyGap = 300ms;  // more than a burst's spacing, less than the 500 ms period

struct ChildReport {
  std::vector<std::string> reads;  // "sample" or the driver's message
  std::vector<long> sample_read_ms;
  long held_up_waits = -1;  // the driver's count of waits it started again
};

// Runs in the child, with the driver of a simulated device that streams at kRateHz.
void child_main(int report_fd, hardware::Magnetometer& driver) {
  FILE* report = ::fdopen(report_fd, "w");
  try {
    for (int i = 0; i < kReads; ++i) {
      // Just after a sample of the steady stream, the next one is a whole period away. After a
      // stop the simulator sends the ticks it missed at once, so a sample that came quickly may be
      // one of those: read on until one came at the stream's pace.
      for (auto before = std::chrono::steady_clock::now();; before = std::chrono::steady_clock::now()) {
        driver.read_after(real_clock().now(), kWarmUpTimeout);
        if (std::chrono::steady_clock::now() - before > kSteadyGap) break;
      }
      std::thread stopper([] {
        std::this_thread::sleep_for(kStopAfter);
        ::kill(::getpid(), SIGSTOP);
      });
      const auto start = std::chrono::steady_clock::now();
      try {
        driver.read_after(real_clock().now(), kTimeout);
        const auto took = std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - start);
        std::fprintf(report, "sample %lld\n", static_cast<long long>(took.count()));
      } catch (const hardware::HardwareError& e) {
        std::fprintf(report, "%s\n", e.what());
      }
      stopper.join();
      std::fflush(report);
    }
    std::fprintf(report, "held_up_waits %llu\n", static_cast<unsigned long long>(driver.stats().held_up_waits));
    std::fclose(report);
    ::_exit(0);
  } catch (...) {
    ::_exit(2);
  }
}

ChildReport run_held_up(const std::function<void(int)>& child) {
  int report[2];
  if (::pipe(report) != 0) throw std::runtime_error("pipe failed");
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    ::close(report[0]);
    child(report[1]);
    ::_exit(4);
  }
  ::close(report[1]);
  int status = 0;
  int stops = 0;
  while (::waitpid(pid, &status, WUNTRACED) == pid && WIFSTOPPED(status)) {
    ++stops;
    std::this_thread::sleep_for(kHeldFor);
    ::kill(pid, SIGCONT);
  }
  EXPECT_EQ(stops, kReads);
  std::string text;
  char buffer[512];
  for (ssize_t n; (n = ::read(report[0], buffer, sizeof buffer)) > 0;) text.append(buffer, static_cast<std::size_t>(n));
  ::close(report[0]);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "child status " << status << ", report:\n" << text;
  ChildReport out;
  std::size_t start = 0;
  for (std::size_t end; (end = text.find('\n', start)) != std::string::npos; start = end + 1) {
    const std::string line = text.substr(start, end - start);
    if (line.rfind("held_up_waits ", 0) == 0) {
      out.held_up_waits = std::stol(line.substr(14));
    } else if (line.rfind("sample ", 0) == 0) {
      out.reads.push_back("sample");
      out.sample_read_ms.push_back(std::stol(line.substr(7)));
    } else {
      out.reads.push_back(line);
    }
  }
  return out;
}

void expect_every_read_a_sample(const ChildReport& r) {
  ASSERT_EQ(r.reads.size(), static_cast<std::size_t>(kReads));
  for (const std::string& read : r.reads) EXPECT_EQ(read, "sample");
  // A read proves something only if the stop fell inside it (it lasted through the stop). The
  // stop comes 20 ms into a wait for a sample 500 ms away; on a loaded machine the child may run
  // late enough for a sample to come first, so most reads, not all.
  int stopped_inside = 0;
  for (const long ms : r.sample_read_ms) stopped_inside += ms >= kHeldFor.count() ? 1 : 0;
  EXPECT_GE(stopped_inside, kReads - 2);
  // How many of those waits the driver found slept through and started again; in the others the
  // simulator's line reached the driver before it looked (a race, so not asserted).
  std::printf("[ figure ] %d of %d reads stopped inside for %lld ms, %ld waits started again\n", stopped_inside,
              kReads, static_cast<long long>(kHeldFor.count()), r.held_up_waits);
}

TEST(HeldUpProcess, TheSensorsStreamIsNotReportedStalledWhenTheProcessSleptThroughTheWait) {
  const ChildReport r = run_held_up([](int report_fd) {
    ManualClock clock;
    sim::World world(sim::WorldConfig{}, clock);
    sim::SimSensorConfig sc;
    sc.rate_hz = kRateHz;
    sim::SimSensorDevice device(world, sc);
    device.start();
    hardware::SensorConfig c;
    c.serial.path = device.path();
    c.rate_hz = kRateHz;
    c.open_timeout = 2000ms;
    hardware::Hmc5883lBridge sensor(c);
    sensor.open();
    child_main(report_fd, sensor);
  });
  expect_every_read_a_sample(r);
}

TEST(HeldUpProcess, TheReferencesStreamIsNotReportedStalledWhenTheProcessSleptThroughTheWait) {
  const ChildReport r = run_held_up([](int report_fd) {
    ManualClock clock;
    sim::World world(sim::WorldConfig{}, clock);
    sim::SimReferenceConfig sc;
    sc.rate_hz = kRateHz;
    sim::SimReferenceDevice device(world, sc);
    device.start();
    hardware::ReferenceConfig c;
    c.serial.path = device.path();
    c.open_timeout = 2000ms;
    hardware::ReferenceMagnetometer reference(c);
    reference.open();
    child_main(report_fd, reference);
  });
  expect_every_read_a_sample(r);
}

}  // namespace held_up
}  // namespace helmcal::test
