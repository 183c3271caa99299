// Both solvers on 200, 10^4 and 10^6 points of the simulated Table I sensor at 60 uT, with the
// per-axis noise of 4 averaged samples (0.075 uT). Times the solve on prepared (normalised) data;
// counters: iterations (LM) or epochs (SGD), final std over the noise floor, and for SGD the
// sample updates per second.
#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <numbers>
#include <random>

#include "calibration/calibrate.hpp"
#include "calibration/cross_validation.hpp"
#include "calibration/error_stats.hpp"
#include "calibration/heading.hpp"
#include "calibration/inverse_model.hpp"
#include "calibration/model_gradient.hpp"
#include "calibration/noise_floor.hpp"
#include "calibration/solvers.hpp"
#include "calibration/rotation.hpp"
#include "calibration/sphere_points.hpp"
#include "calibration/vector_calibration.hpp"
#include "calibration/vector_fit.hpp"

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

// What calibrate() adds for the scalar cross-validation: five LM refits on 4/5 of the points
// (the fit on all of them is calibrate()'s own). 25000 points: scripts/bench-calibrate.sh's file.
void BM_CrossValidateScalar(benchmark::State& state) {
  const auto& raw = data_set(static_cast<int>(state.range(0)));
  CalibrationOptions options;
  const Constants fitted = solve_lm(raw, options).constants;
  CrossValidation cv;
  for (auto _ : state) {
    cv = cross_validate_scalar(raw, options, fitted);
    benchmark::DoNotOptimize(cv.held_out_rms_ut);
  }
  state.counters["ratio"] = cv.ratio;
  state.counters["limit"] = cv.limit_ratio;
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

// The vector fit (calibration/vector_fit.hpp) on the Table I sensor mounted 1.7 deg about an
// oblique axis; the applied field is known. 200 points, and 10^6 one-sample points (10^6 samples).
const Eigen::Matrix3d& mounting() {
  static const Eigen::Matrix3d r = rotation_exp(Vec3(1, 2, 3).normalized() * (1.7 * std::numbers::pi / 180.0));
  return r;
}

std::vector<VectorPoint> vector_points(int n, std::uint64_t seed) {
  const Constants truth = Constants::paper_table1();
  const std::vector<Vec3> dirs = n <= 200 ? equal_area_points(n) : uniform_random_points(n, 11);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, kNoiseUt / kFieldUt);
  std::vector<VectorPoint> pts;
  pts.reserve(dirs.size());
  for (const Vec3& d : dirs)
    pts.push_back({distort(truth, mounting().transpose() * d) + Vec3(noise(rng), noise(rng), noise(rng)), d});
  return pts;
}

void BM_Vector(benchmark::State& state) {
  const auto pts = vector_points(static_cast<int>(state.range(0)), 3);
  VectorFit fit;
  for (auto _ : state) {
    fit = fit_vector(pts, VectorFitSettings{});
    benchmark::DoNotOptimize(fit.rotation);
  }
  state.counters["iterations"] = fit.fit.iterations;
  state.counters["converged"] = fit.fit.converged ? 1 : 0;
  state.counters["angle_error_deg"] =
      rotation_log(fit.rotation * mounting().transpose()).norm() * 180.0 / std::numbers::pi;
}

// What noise alone does to the worst heading error, with the true constants and rotation (no fit):
// the corrected noise of point i is R J_i n_i (n_i the raw noise, sigma_N / sqrt(k) per axis), and
// its part along h_i, the horizontal unit vector perpendicular to b_i, turns the heading by
// sigma_i = sigma_N / sqrt(k) |J_i^T R^T h_i| / |b_xy,i| (normalised units, radians). The points
// are independent, so P(worst <= x) = prod_i erf(x / (sigma_i sqrt 2)); its quantile q by bisection.
// q in (0, 1): the quantile (deg); with q <= 0, P(worst > -q deg) instead.
double noise_only_worst_heading_quantile_deg(double noise_ut, int samples, double q) {
  const Constants truth = Constants::paper_table1();
  std::vector<double> sigma_rad;
  for (const Vec3& u : equal_area_points(200)) {
    if (u.head<2>().norm() < 0.5 * u.norm()) continue;  // calibration/heading.hpp's selection
    const Vec3 h = Vec3(-u.y(), u.x(), 0.0) / u.head<2>().norm();
    const Eigen::Matrix3d j = model_jacobian_raw(truth, distort(truth, mounting().transpose() * u));
    sigma_rad.push_back(noise_ut / kFieldUt / std::sqrt(samples) *
                        (j.transpose() * mounting().transpose() * h).norm() / u.head<2>().norm());
  }
  auto cdf = [&](double x_rad) {
    double p = 1.0;
    for (double s : sigma_rad) p *= std::erf(x_rad / (s * std::numbers::sqrt2));
    return p;
  };
  if (q <= 0.0) return 1.0 - cdf(-q * std::numbers::pi / 180.0);
  double lo = 0.0, hi = 0.1;
  for (int i = 0; i < 100; ++i) (cdf(0.5 * (lo + hi)) < q ? lo : hi) = 0.5 * (lo + hi);
  return 0.5 * (lo + hi) * 180.0 / std::numbers::pi;
}

// The worst heading error of the truth (true constants and rotation) on noisy samples: what the
// noise alone leaves on this draw, the floor any fit's worst heading stands on.
double truth_worst_heading_deg(const std::vector<Sample>& samples) {
  std::map<long, std::pair<Vec3, int>> sums;
  std::map<long, Vec3> applied;
  for (const Sample& s : samples) {
    auto [it, fresh] = sums.try_emplace(s.point, Vec3::Zero(), 0);  // Eigen does not zero a Vec3
    auto& [sum, n] = it->second;
    sum += s.reading_ut / kFieldUt;
    ++n;
    applied[s.point] = *s.applied_ut / kFieldUt;
  }
  std::vector<Vec3> corrected, truth_applied;
  for (const auto& [id, sn] : sums) {
    corrected.push_back(apply_vector(Constants::paper_table1(), mounting(), sn.first / static_cast<double>(sn.second)));
    truth_applied.push_back(applied[id]);
  }
  return heading_error(corrected, truth_applied)->max_deg;
}

// The honesty figure: over 200 noise draws of 200 points x 4 samples at 0.15 uT, the
// spread of the rotation error about each axis over the mean reported sigma (goal: 0.8-1.2), and
// the worst heading error after the vector and the scalar fit over the draws.
void BM_VectorSigmaHonesty(benchmark::State& state) {
  const int draws = 200;
  for (auto _ : state) {
    Vec3 sum = Vec3::Zero(), sq = Vec3::Zero(), sigma = Vec3::Zero();
    double heading_vector = 0.0, heading_scalar = 0.0, worst_angle_error = 0.0;
    double heading_truth = 0.0, mean_heading_vector = 0.0, mean_heading_truth = 0.0, worst_excess = 0.0;
    for (int d = 0; d < draws; ++d) {
      std::vector<Sample> samples;
      const Constants truth = Constants::paper_table1();
      std::mt19937_64 rng(500 + d);
      std::normal_distribution<double> noise(0.0, 0.15);
      long id = 0;
      for (const Vec3& u : equal_area_points(200)) {
        const Vec3 raw = distort(truth, mounting().transpose() * u) * kFieldUt;
        for (int k = 0; k < 4; ++k)
          samples.push_back({raw + Vec3(noise(rng), noise(rng), noise(rng)), id, u * kFieldUt, false});
        ++id;
      }
      const VectorReport v = calibrate_vector(samples, CalibrationOptions{});
      const CalibrationReport s = calibrate(samples, CalibrationOptions{});
      const Vec3 e = rotation_log(v.rotation * mounting().transpose()) * 180.0 / std::numbers::pi;
      sum += e;
      sq += e.cwiseProduct(e);
      sigma += v.rotation_sigma_deg;
      worst_angle_error = std::max(worst_angle_error, e.norm());
      heading_vector = std::max(heading_vector, v.metrics.heading_max_deg);
      const double truth_worst = truth_worst_heading_deg(samples);
      heading_truth = std::max(heading_truth, truth_worst);
      mean_heading_vector += v.metrics.heading_max_deg / draws;
      mean_heading_truth += truth_worst / draws;
      worst_excess = std::max(worst_excess, v.metrics.heading_max_deg - truth_worst);
      heading_scalar = std::max(heading_scalar, s.heading_after->max_deg);
    }
    for (int a = 0; a < 3; ++a) {
      const double mean = sum(a) / draws;
      const double spread = std::sqrt((sq(a) - draws * mean * mean) / (draws - 1));
      state.counters[std::string("spread_over_sigma_") + "xyz"[a]] = spread / (sigma(a) / draws);
    }
    state.counters["worst_angle_error_deg"] = worst_angle_error;
    state.counters["worst_heading_vector_deg"] = heading_vector;
    state.counters["worst_heading_scalar_deg"] = heading_scalar;
    state.counters["mean_worst_heading_vector_deg"] = mean_heading_vector;
    state.counters["noise_only_worst_heading_deg"] = heading_truth;
    state.counters["noise_only_mean_worst_heading_deg"] = mean_heading_truth;
    state.counters["max_fit_minus_noise_only_deg"] = worst_excess;
    state.counters["noise_only_worst_median_deg"] = noise_only_worst_heading_quantile_deg(0.15, 4, 0.5);
    state.counters["noise_only_worst_p995_deg"] = noise_only_worst_heading_quantile_deg(0.15, 4, 0.995);
    state.counters["noise_only_p_worst_above_0p35_deg"] = noise_only_worst_heading_quantile_deg(0.15, 4, -0.35);
    state.counters["noise_only_p_worst_above_0p25_deg"] = noise_only_worst_heading_quantile_deg(0.15, 4, -0.25);
  }
}

// calibrate() on a 2e4-row stream (one sample a row, no repeats: the stream noise floor) of the
// Table I sensor with 2 % of the rows pushed 3 uT along the field, with and without --huber
// (range(0) = 1). The goal: Huber within 3x the plain fit's time.
std::vector<Sample> stream_with_outliers(int n) {
  const Constants truth = Constants::paper_table1();
  std::mt19937_64 rng(9);
  std::normal_distribution<double> noise(0.0, 0.15);
  std::vector<Sample> out;
  for (int i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / n, s = 3.0 * t - std::floor(3.0 * t);
    const double z = s < 0.5 ? 1.0 - 4.0 * s : -3.0 + 4.0 * s, phi = 2.0 * std::numbers::pi * 60.0 * t;
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    const Vec3 d(r * std::cos(phi), r * std::sin(phi), z);
    Sample sample;
    sample.reading_ut = distort(truth, d) * kFieldUt + Vec3(noise(rng), noise(rng), noise(rng));
    if (i % 50 == 0) sample.reading_ut += 3.0 * d;
    out.push_back(sample);
  }
  return out;
}

void BM_CalibrateStreamHuber(benchmark::State& state) {
  static const std::vector<Sample> samples = stream_with_outliers(20000);
  CalibrationOptions options;
  options.huber = state.range(0) != 0;
  CalibrationReport r;
  for (auto _ : state) {
    r = calibrate(samples, options);
    benchmark::DoNotOptimize(r.fit.constants);
  }
  state.counters["iterations"] = r.fit.iterations;
  state.counters["std_over_floor"] = r.residual_to_floor;
}

// The hard cases of tests/calibration/hard_cases_test.cpp as figures: sensors with offsets of
// range(0)/10 fields, scales 0.6-1.6, non-orthogonality up to 10 deg, 400 random directions,
// seeds 1..20: the worst |fit - truth| / sigma over the 12 constants and the seeds, and the
// smallest scale found (a collapse shows as B near 0).
void BM_HardCaseOffsets(benchmark::State& state) {
  const double offset = static_cast<double>(state.range(0)) / 10.0;
  double worst = 0.0, smallest_scale = 1e9;
  int accepted = 0, seeds = 0;
  for (auto _ : state) {
    worst = 0.0;
    accepted = seeds = 0;
    for (std::uint64_t seed = 1; seed <= 20; ++seed, ++seeds) {
      std::mt19937_64 rng(100 + seed);
      std::uniform_real_distribution<double> unit(0.0, 1.0);
      std::normal_distribution<double> gauss(0.0, 1.0);
      Constants truth;
      for (int i = 0; i < 3; ++i) {
        truth.B(i) = 0.6 + 1.0 * unit(rng);
        truth.C(i) = 0.008 * unit(rng);
      }
      const double o = std::tan(10.0 * std::numbers::pi / 180.0);
      truth.O_yx = o * (2.0 * unit(rng) - 1.0);
      truth.O_zy = o * (2.0 * unit(rng) - 1.0);
      truth.O_zx = o * (2.0 * unit(rng) - 1.0);
      truth.A = offset * Vec3(gauss(rng), gauss(rng), gauss(rng)).normalized();
      std::normal_distribution<double> noise(0.0, 0.15);
      std::vector<Sample> samples;
      for (const Vec3& d : uniform_random_points(400, seed)) {
        Sample s;
        s.reading_ut = distort(truth, d) * kFieldUt + Vec3(noise(rng), noise(rng), noise(rng));
        samples.push_back(s);
      }
      CalibrationOptions options;
      options.noise_ut = 0.15;
      const CalibrationReport r = calibrate(samples, options);
      const ParameterVector z = (r.fit.constants.to_vector() - truth.to_vector()).cwiseQuotient(r.fit.sigma.to_vector());
      worst = std::max(worst, z.cwiseAbs().maxCoeff());
      smallest_scale = std::min(smallest_scale, r.fit.constants.B.minCoeff());
      accepted += r.verdict.accepted ? 1 : 0;
    }
  }
  state.counters["worst_z"] = worst;
  state.counters["smallest_B"] = smallest_scale;
  state.counters["accepted_of_20"] = accepted;
}

BENCHMARK(BM_CalibrateStreamHuber)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_HardCaseOffsets)->Arg(0)->Arg(8)->Arg(15)->Arg(30)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Vector)->Arg(200)->Arg(1000000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_VectorSigmaHonesty)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Lm)->Arg(200)->Arg(10000)->Arg(1000000)->Unit(benchmark::kMillisecond);
// Epoch caps: 200 points need ~10^3 epochs to settle; large sets settle in fewer epochs (more
// updates per epoch), and 10^6 is capped so one run stays near a second.
BENCHMARK(BM_Sgd)->Args({200, 20000})->Args({10000, 2000})->Args({1000000, 30})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CrossValidateScalar)->Arg(200)->Arg(25000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CalibratePaperDataSet)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
