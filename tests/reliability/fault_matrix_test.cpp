// The fault matrix (docs/reliability.md): each fault injected into the simulated lab at one phase of a small
// campaign (Earth-field estimate, ramp, settle, sampling, between orientations), run by the real
// engine through the real drivers. Each case states its expected outcome (recovered: the run
// completes; stopped: it ends failed or aborted with a clear message), and every case must end
// with the coils at zero and outputs off on the simulated supply, measurements.csv holding only
// complete rows, and (after a resume when it stopped) every point exactly once.
//
// Each case writes its row of the table to fault_matrix/<fault>__<phase>.md in the test's working
// folder; scripts/fault-matrix.sh gathers them into docs/reliability.md.
// SIGKILL of the process mid-point needs a process of its own: process_faults_test.cpp.
#include <gtest/gtest.h>
#include <signal.h>

#include <atomic>
#include <fstream>
#include <mutex>

#include "hardware/assembly/lab_with_operator.hpp"
#include "sequencer/interrupts.hpp"
#include "tests/reliability/campaign_rig.hpp"
#include "tests/reliability/probes.hpp"

namespace {

using namespace helmcal;
using namespace helmcal::reliability;
namespace fs = std::filesystem;

enum class Phase { earth_field, ramp, settle, sampling, between_orientations };
enum class Fault {
  modbus_drop_burst,
  modbus_late_burst,
  modbus_exception_burst,
  connection_closed,
  supply_trip,
  serial_garbage_partial,
  stalled_stream,
  sensor_unplugged,
  sensor_overflow,
  sigint_twice,
};

const char* name(Phase p) {
  switch (p) {
    case Phase::earth_field: return "earth_field";
    case Phase::ramp: return "ramp";
    case Phase::settle: return "settle";
    case Phase::sampling: return "sampling";
    case Phase::between_orientations: return "between_orientations";
  }
  return "?";
}

const char* name(Fault f) {
  switch (f) {
    case Fault::modbus_drop_burst: return "modbus_drop_burst";
    case Fault::modbus_late_burst: return "modbus_late_burst";
    case Fault::modbus_exception_burst: return "modbus_exception_burst";
    case Fault::connection_closed: return "connection_closed";
    case Fault::supply_trip: return "supply_trip";
    case Fault::serial_garbage_partial: return "serial_garbage_partial";
    case Fault::stalled_stream: return "stalled_stream";
    case Fault::sensor_unplugged: return "sensor_unplugged";
    case Fault::sensor_overflow: return "sensor_overflow";
    case Fault::sigint_twice: return "sigint_twice";
  }
  return "?";
}

// What the fault does, in words for the table.
const char* description(Fault f) {
  switch (f) {
    case Fault::modbus_drop_burst: return "every Modbus reply dropped for 250 ms";
    case Fault::modbus_late_burst: return "every Modbus reply 700 ms late (timeout 500 ms) for 300 ms";
    case Fault::modbus_exception_burst: return "every Modbus reply an exception (6, busy) for 250 ms";
    case Fault::connection_closed: return "the Modbus connection closed by the device";
    case Fault::supply_trip: return "over-current trip of the supply (status bit 0)";
    case Fault::serial_garbage_partial: return "noise lines (40%) and cut lines (30%) for 400 ms";
    case Fault::stalled_stream: return "the stream stops (and stays stopped)";
    case Fault::sensor_unplugged: return "the serial device unplugged for 300 ms";
    case Fault::sensor_overflow: return "every axis reads -4096 (and stays so)";
    case Fault::sigint_twice: return "Ctrl-C twice (SIGINT, SIGINT)";
  }
  return "?";
}

struct Expected {
  bool recovered;        // true: the run completes despite the fault
  std::string message;   // when stopped: a fragment the run's reason must contain
};

Expected expected(Fault f, Phase p) {
  switch (f) {
    case Fault::modbus_drop_burst:
    case Fault::modbus_late_burst:
    case Fault::connection_closed:
    case Fault::serial_garbage_partial:
    case Fault::sensor_unplugged:
      return {true, ""};  // retry, reconnect or skip: the run carries on
    case Fault::modbus_exception_burst:
      // Exception replies come back at once, so the driver's retries are spent within the burst.
      return {false, "busy"};
    case Fault::supply_trip:
      // While the outputs are off (the operator turns the satellite) a trip is latched, reported
      // and cleared when the outputs come back on; with current flowing it stops the run.
      if (p == Phase::between_orientations) return {true, ""};
      return {false, "trip"};
    case Fault::stalled_stream:
      return {false, "stalled"};
    case Fault::sensor_overflow:
      // Saturated samples are recorded flagged (overflow=1; calibration drops them) and the run
      // goes on: the data are kept for the operator to judge.
      return {true, ""};
    case Fault::sigint_twice:
      return {false, "aborted"};
  }
  return {false, ""};
}

struct Case {
  Fault fault;
  Phase phase;
};

std::string case_name(const Case& c) { return std::string(name(c.fault)) + "__" + name(c.phase); }

class FaultMatrix : public ::testing::TestWithParam<Case> {};

// Injects and (for bursts) later clears the fault; the engine's thread calls fire() from a probe.
class Injector {
 public:
  Injector(sim::SimulatedLab& lab, Fault fault, Phase phase) : lab_(lab), fault_(fault), phase_(phase) {}
  ~Injector() {
    if (clearer_.joinable()) clearer_.join();
  }

  bool fired() const { return fired_; }

  void fire() {
    if (fired_.exchange(true)) return;
    const std::string device = phase_ == Phase::earth_field ? "reference" : "sensor";
    auto set_serial = [this, device](const sim::SerialFaults& f) {
      if (device == "reference") lab_.set_reference_faults(f);
      else lab_.set_sensor_faults(f);
    };
    switch (fault_) {
      case Fault::modbus_drop_burst: {
        sim::ModbusFaults m;
        m.drop_probability = 1.0;
        lab_.set_modbus_faults(m);
        clear_after(250ms, [this] { lab_.set_modbus_faults({}); });
        break;
      }
      case Fault::modbus_late_burst: {
        sim::ModbusFaults m;
        m.late_probability = 1.0;
        m.late_ms = 700;
        lab_.set_modbus_faults(m);
        clear_after(300ms, [this] { lab_.set_modbus_faults({}); });
        break;
      }
      case Fault::modbus_exception_burst: {
        sim::ModbusFaults m;
        m.exception_probability = 1.0;
        lab_.set_modbus_faults(m);
        clear_after(250ms, [this] { lab_.set_modbus_faults({}); });
        break;
      }
      case Fault::connection_closed:
        lab_.close_modbus_connections();
        break;
      case Fault::supply_trip:
        lab_.supply().trip(0);
        break;
      case Fault::serial_garbage_partial: {
        sim::SerialFaults s;
        s.garbage_probability = 0.4;
        s.partial_probability = 0.3;
        set_serial(s);
        clear_after(400ms, [set_serial] { set_serial({}); });
        break;
      }
      case Fault::stalled_stream: {
        sim::SerialFaults s;
        s.stalled = true;
        set_serial(s);
        break;
      }
      case Fault::sensor_unplugged: {
        sim::SerialFaults s;
        s.unplugged = true;
        set_serial(s);
        clear_after(300ms, [set_serial] { set_serial({}); });
        break;
      }
      case Fault::sensor_overflow: {
        sim::SerialFaults s;
        s.overflow = true;
        lab_.set_sensor_faults(s);
        break;
      }
      case Fault::sigint_twice:
        // Through the real signal path: SignalScope's handler, as the operator's Ctrl-C.
        ::raise(SIGINT);
        ::raise(SIGINT);
        break;
    }
  }

  void clear_all() {
    if (clearer_.joinable()) clearer_.join();
    lab_.set_modbus_faults({});
    lab_.set_sensor_faults({});
    lab_.set_reference_faults({});
    lab_.supply().clear_faults();
  }

 private:
  void clear_after(std::chrono::milliseconds delay, std::function<void()> clear) {
    clearer_ = std::thread([delay, clear = std::move(clear)] {
      std::this_thread::sleep_for(delay);
      clear();
    });
  }

  sim::SimulatedLab& lab_;
  Fault fault_;
  Phase phase_;
  std::atomic<bool> fired_{false};
  std::thread clearer_;
};

void write_row(const Case& c, const Expected& e, const std::string& first_run, bool resumed, bool passed) {
  fs::create_directories("fault_matrix");
  std::ofstream out("fault_matrix/" + case_name(c) + ".md");
  std::string observed = first_run;
  for (char& ch : observed)
    if (ch == '|' || ch == '\n') ch = ' ';
  if (observed.size() > 140) observed = observed.substr(0, 137) + "...";
  out << "| " << name(c.fault) << " | " << name(c.phase) << " | " << description(c.fault) << " | "
      << (e.recovered ? "recovered" : "stopped safely") << " | " << observed << " | "
      << (resumed ? "resumed, every point once" : "complete, every point once") << " | "
      << (passed ? "pass" : "FAIL") << " |\n";
}

TEST_P(FaultMatrix, EndsSafeCompleteAndResumable) {
  const Case c = GetParam();
  const Expected e = expected(c.fault, c.phase);
  const sequencer::Procedure procedure = sequencer::parse_procedure(campaign_procedure_text(), "fault-matrix.yaml");

  sim::SimulatedLab lab(fast_simulated_config());
  lab.start();
  hardware::LabConfig driven = lab.lab_config();
  make_driver_config_fast(driven);
  TempDir run_dir("matrix");

  std::string first_run;
  {
    hardware::Lab drivers = sim::make_lab_with_operator(driven);
    Injector injector(lab, c.fault, c.phase);
    std::mutex m;
    int sensor_reads = 0;
    int set_calls = 0;
    bool turned = false;  // the fixture has been set once (the sweeps began)
    // The third point of the first sweep is where ramp, settle and sampling faults strike.
    const int reads_before_point = 2 * kSamplesPerPoint;
    ProbeSupply supply(*drivers.supply, [&](bool entering, const hardware::Vec3&) {
      std::lock_guard lock(m);
      if (entering) ++set_calls;
      if (c.phase == Phase::earth_field && entering && !turned && set_calls == 3) injector.fire();
      if (c.phase == Phase::ramp && entering && sensor_reads >= reads_before_point) injector.fire();
      if (c.phase == Phase::settle && !entering && sensor_reads >= reads_before_point) injector.fire();
    });
    ProbeMagnetometer sensor(drivers.sensor(), [&] {
      std::lock_guard lock(m);
      if (c.phase == Phase::sampling && sensor_reads == reads_before_point) injector.fire();
      ++sensor_reads;
    });
    ProbeFixture fixture(*drivers.fixture, [&](hardware::Orientation o) {
      std::lock_guard lock(m);
      if (c.phase == Phase::between_orientations && turned && o == hardware::Orientation::z180) injector.fire();
      turned = true;
    });
    sequencer::Interrupts irq;
    sequencer::SignalScope signals(irq);
    FakeOperator op;
    const RunOutcome r = run_campaign(procedure, driven, run_dir.path().string(), false,
                                      {&supply, &sensor, drivers.reference.get(), &fixture}, irq, op);
    EXPECT_TRUE(injector.fired()) << "the probe never reached the phase";
    EXPECT_TRUE(r.error.empty()) << "exception escaped the engine: " << r.error;
    first_run = std::string(sequencer::to_string(r.summary.outcome)) +
                (r.summary.reason.empty() ? "" : ": " + r.summary.reason);
    if (e.recovered) {
      EXPECT_EQ(r.summary.outcome, sequencer::RunState::done) << first_run;
    } else {
      EXPECT_NE(r.summary.outcome, sequencer::RunState::done) << first_run;
      EXPECT_NE(r.summary.reason.find(e.message), std::string::npos) << first_run;
    }
    expect_coils_safe(lab);
    expect_complete_rows(run_dir.path() / "measurements.csv");
    injector.clear_all();
  }

  bool resumed = false;
  if (!HasFailure()) {
    // Stopped: the operator fixes the cause and resumes, as `helmcal run --resume` does.
    const fs::path csv = run_dir.path() / "measurements.csv";
    if (read_text(run_dir.path() / "run.json").find("\"done\"") == std::string::npos) {
      resumed = true;
      const RunOutcome r = resume_campaign(procedure, driven, run_dir.path().string());
      EXPECT_TRUE(r.error.empty()) << r.error;
      EXPECT_EQ(r.summary.outcome, sequencer::RunState::done) << r.summary.reason;
      expect_coils_safe(lab);
    }
    expect_complete_rows(csv);
    expect_every_point_once(csv, 2);
    if (c.fault == Fault::sensor_overflow) {
      int flagged = 0;
      for (const auto& row : runfolder::read_measurements(csv.string())) flagged += row.overflow ? 1 : 0;
      EXPECT_GT(flagged, 0) << "overflow samples were not flagged";
    }
  }
  write_row(c, e, first_run, resumed, !HasFailure());
}

std::vector<Case> all_cases() {
  std::vector<Case> cases;
  for (Fault f : {Fault::modbus_drop_burst, Fault::modbus_late_burst, Fault::modbus_exception_burst,
                  Fault::connection_closed, Fault::supply_trip, Fault::serial_garbage_partial, Fault::stalled_stream,
                  Fault::sensor_unplugged, Fault::sensor_overflow, Fault::sigint_twice})
    for (Phase p : {Phase::earth_field, Phase::ramp, Phase::settle, Phase::sampling, Phase::between_orientations})
      cases.push_back({f, p});
  return cases;
}

INSTANTIATE_TEST_SUITE_P(Cases, FaultMatrix, ::testing::ValuesIn(all_cases()),
                         [](const ::testing::TestParamInfo<Case>& info) { return case_name(info.param); });

}  // namespace
