// Both solvers on 200, 10^4 and 10^6 points of the simulated Table I sensor at 60 uT, with the
// per-axis noise of 4 averaged samples (0.075 uT). Times the solve on prepared (normalised) data;
// counters: iterations (LM) or epochs (SGD), final std over the noise floor, and for SGD the
// sample updates per second.
#include <benchmark/benchmark.h>

#include <map>
#include <random>

#include "calibration/calibrate.hpp"
#include "calibration/error_stats.hpp"
#include "calibration/inverse_model.hpp"
#include "calibration/noise_floor.hpp"
#include "calibration/solvers.hpp"
#include "calibration/sphere_points.hpp"

namespace {

using namespace helmcal::calibration;

constexpr double kFieldUt = 60.0;
constexpr double kNoiseUt = 0.075;

const std::vector<Vec3>& data_set(int n) {
  static std::map<int, std::vector<Vec3>> cache;
  auto it = cache.find(n);
  if (it != cache.end()) return it->second;
  const Constants truth = Constants::paper_table1();
  const std::vector<Vec3> dirs = n <= 200 ? equal_area_points(n) : uniform_random_points(n, 11);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, kNoiseUt / kFieldUt);
  std::vector<Vec3> raw;
  raw.reserve(dirs.size());
  for (const Vec3& d : dirs) raw.push_back(distort(truth, d) + Vec3(noise(rng), noise(rng), noise(rng)));
  return cache.emplace(n, std::move(raw)).first->second;
}

void report(benchmark::State& state, const FitResult& fit, const std::vector<Vec3>& raw) {
  std::vector<Vec3> corrected;
  corrected.reserve(raw.size());
  for (const Vec3& x : raw) corrected.push_back(correct(fit.constants, x));
  const double std_ut = error_stats(magnitude_deltas(corrected), kFieldUt).std_ut;
  const double floor =
      noise_floor_ut(fit.constants, raw, std::vector<int>(raw.size(), 1), kNoiseUt, kParameterCount);
  state.counters["iterations"] = fit.iterations;
  state.counters["converged"] = fit.converged ? 1 : 0;
  state.counters["std_over_floor"] = std_ut / floor;
}

void BM_Lm(benchmark::State& state) {
  const auto& raw = data_set(static_cast<int>(state.range(0)));
  CalibrationOptions options;
  FitResult fit;
  for (auto _ : state) {
    fit = solve_lm(raw, options);
    benchmark::DoNotOptimize(fit.constants);
  }
  report(state, fit, raw);
}

void BM_Sgd(benchmark::State& state) {
  const auto& raw = data_set(static_cast<int>(state.range(0)));
  CalibrationOptions options;
  options.solver = "sgd";
  options.max_epochs = static_cast<int>(state.range(1));
  FitResult fit;
  double updates = 0.0;
  for (auto _ : state) {
    fit = solve_sgd(raw, options);
    benchmark::DoNotOptimize(fit.constants);
    updates += static_cast<double>(fit.iterations) * static_cast<double>(raw.size());
  }
  report(state, fit, raw);
  state.counters["updates_per_s"] = benchmark::Counter(updates, benchmark::Counter::kIsRate);
}

// The whole calibrate() of the paper's data set: 200 points x 4 samples, averaging included.
void BM_CalibratePaperDataSet(benchmark::State& state) {
  std::vector<Sample> samples;
  const Constants truth = Constants::paper_table1();
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, 0.15);
  long id = 0;
  for (const Vec3& d : equal_area_points(200)) {
    for (int k = 0; k < 4; ++k)
      samples.push_back({distort(truth, d) * kFieldUt + Vec3(noise(rng), noise(rng), noise(rng)), id,
                         d * kFieldUt, false});
    ++id;
  }
  CalibrationReport r;
  for (auto _ : state) {
    r = calibrate(samples, CalibrationOptions{});
    benchmark::DoNotOptimize(r.fit.constants);
  }
  state.counters["iterations"] = r.fit.iterations;
  state.counters["std_over_floor"] = r.residual_to_floor;
}

BENCHMARK(BM_Lm)->Arg(200)->Arg(10000)->Arg(1000000)->Unit(benchmark::kMillisecond);
// Epoch caps: 200 points need ~10^3 epochs to settle; large sets settle in fewer epochs (more
// updates per epoch), and 10^6 is capped so one run stays near a second.
BENCHMARK(BM_Sgd)->Args({200, 20000})->Args({10000, 2000})->Args({1000000, 30})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CalibratePaperDataSet)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
