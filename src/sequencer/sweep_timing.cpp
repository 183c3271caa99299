#include "sequencer/sweep_timing.hpp"

#include <spdlog/fmt/fmt.h>

namespace helmcal::sequencer {

namespace {
double seconds(SweepTiming::Duration d) { return std::chrono::duration<double>(d).count(); }
}  // namespace

double SweepTiming::overhead_ms_per_point() const {
  return points > 0 ? 1000.0 * seconds(overhead()) / static_cast<double>(points) : 0.0;
}

double SweepTiming::storage_ms_per_point() const {
  return points > 0 ? 1000.0 * seconds(storage) / static_cast<double>(points) : 0.0;
}

SweepTiming& SweepTiming::operator+=(const SweepTiming& other) {
  ramp += other.ramp;
  settle += other.settle;
  sampling += other.sampling;
  storage += other.storage;
  total += other.total;
  points += other.points;
  return *this;
}

std::string SweepTiming::describe() const {
  return fmt::format("{} points in {:.1f} s: ramp {:.1f} s, settle {:.1f} s, sampling {:.1f} s, sequencer {:.2f} s "
                     "({:.2f} ms/point, of which {:.2f} ms the disk sync)",
                     points, seconds(total), seconds(ramp), seconds(settle), seconds(sampling), seconds(overhead()),
                     overhead_ms_per_point(), storage_ms_per_point());
}

}  // namespace helmcal::sequencer
