// `helmcal orbit` for one day at 1 s steps (86 401 rows): SGP4 of the ISS, IGRF-14 at each row,
// the LVLH body frame, and the CSV text; the file write is left out (it is one atomic write of
// ~9 MB). Target: < 1 s.
#include <benchmark/benchmark.h>

#include "orbit/orbit_csv.hpp"
#include "orbit/orbit_profile.hpp"
#include "orbit/sgp4.hpp"
#include "orbit/tle.hpp"

namespace {

using namespace helmcal::orbit;

void BM_OrbitOneDayAtOneSecond(benchmark::State& state) {
  const Sgp4 sgp4(parse_tle("1 25544U 98067A   18304.35926896  .00001207  00000-0  25703-4 0  9995",
                            "2 25544  51.6420  60.1332 0004268 356.0118  61.1534 15.53880871139693", "bench"));
  ProfileRequest request{.start = parse_iso_utc("2018-10-31T09:00:00Z", "bench"), .duration_s = 86400.0,
                         .step_s = 1.0, .attitude = Attitude::lvlh, .scale = 1.0};
  const UtcTime epoch = sgp4.tle().epoch;
  std::size_t bytes = 0;
  for (auto _ : state) {
    const auto rows = orbit_profile(
        [&](const UtcTime& t) { return sgp4.propagate(days_between(epoch, t) * 1440.0); }, request);
    const std::string csv = format_orbit_csv(rows, {"bench"});
    bytes = csv.size();
    benchmark::DoNotOptimize(csv.data());
  }
  state.counters["rows"] = 86401;
  state.counters["csv_MB"] = static_cast<double>(bytes) / 1e6;
}
BENCHMARK(BM_OrbitOneDayAtOneSecond)->Unit(benchmark::kMillisecond)->Iterations(5);

}  // namespace

BENCHMARK_MAIN();
