// The sequencer's own cost per point: a sweep against the simulated lab (real Modbus TCP and
// ptys) with zero settle and one sample per point at 500 Hz; per-point time minus the sampling
// time is what the engine adds (Modbus round trips, ramp wait, the CSV append and the journal
// append with its one fsync, parsing).
// Run: build/bench/sequencer_bench --benchmark_min_time=1x   (see docs/procedures.md)
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>

#include "hardware/assembly/lab.hpp"
#include "hardware/assembly/lab_with_operator.hpp"
#include "hardware/sim/simulated_lab.hpp"
#include "sequencer/engine.hpp"

namespace {

struct Quiet : helmcal::sequencer::OperatorIo {
  bool confirm(const std::string&) override { return true; }
  bool ask_resume(const std::string&) override { return false; }
  void tell(const std::string&) override {}
};

void BM_SweepPoint(benchmark::State& state) {
  using namespace helmcal;
  const long points = state.range(0);
  const std::string config_path = (std::filesystem::path(__FILE__).parent_path().parent_path() / "tests/integration/sim-fast.yaml").string();
  const hardware::LabConfig config = hardware::load_lab_config(config_path);
  sim::SimulatedLab lab(config);
  lab.start();
  const std::string text = "metadata: {name: bench}\nsteps:\n"
                           "  - earth_field: {samples: 1, settle_s: 0, max_error_ut: 5}\n"
                           "  - sweep: {points: " + std::to_string(points) + ", samples: 1, settle_s: 0}\n";
  const sequencer::Procedure procedure = sequencer::parse_procedure(text, "bench.yaml");
  Quiet op;
  long measured = 0;
  helmcal::sequencer::SweepTiming timing;
  for (auto _ : state) {
    const auto dir = std::filesystem::temp_directory_path() / "helmcal-bench-run";
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    hardware::Lab hw = sim::make_lab_with_operator(lab.lab_config());
    sequencer::Interrupts irq;
    sequencer::EngineOptions o;
    o.run_dir = dir.string();
    o.operator_io = &op;
    o.interrupts = &irq;
    o.console_log = false;
    sequencer::Engine engine(procedure, {hw.supply.get(), &hw.sensor(), hw.reference.get(), hw.fixture.get(),
                                         config.coils.matrix_ut_per_a, config.coils.earth_field_max_ut, {}},
                             o);
    const auto summary = engine.run();
    measured += summary.points_measured;
    timing += summary.sweep_timing;
    hw.sensor().close();
    hw.reference->close();
  }
  state.counters["points"] = static_cast<double>(measured);
  state.counters["sensor_rate_hz"] = 500;
  // The sequencer's own wall time per point beyond ramp, settle and sampling (the goal: < 2 ms).
  state.counters["sequencer_ms_per_point"] = timing.overhead_ms_per_point();
  state.counters["disk_sync_ms_per_point"] = timing.storage_ms_per_point();
  // The goal: under 0.5 ms per point beyond the one disk sync.
  state.counters["beyond_sync_ms_per_point"] = timing.overhead_ms_per_point() - timing.storage_ms_per_point();
  const auto per_point_ms = [&](auto d) {
    return timing.points ? 1000.0 * std::chrono::duration<double>(d).count() / static_cast<double>(timing.points) : 0.0;
  };
  state.counters["ramp_ms_per_point"] = per_point_ms(timing.ramp);
  state.counters["sampling_ms_per_point"] = per_point_ms(timing.sampling);
}
BENCHMARK(BM_SweepPoint)->Arg(100)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
