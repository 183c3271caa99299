#pragma once
// Where a sweep's wall time goes. Ramping (with the driver's wait for the readback), settling and
// sampling are the lab's physics; what is left is the sequencer's own cost per point (Modbus
// readback, CSV and journal fsync, bookkeeping). Logged after each sweep and measured by
// bench/sequencer_bench.
#include <chrono>
#include <string>

namespace helmcal::sequencer {

struct SweepTiming {
  using Duration = std::chrono::steady_clock::duration;
  Duration ramp{};      // CoilSupply::set_currents: ramp at the slew limit + readback settle
  Duration settle{};    // the procedure's settle_s
  Duration sampling{};  // waiting for and reading the sensor's samples
  Duration storage{};   // appending the point to measurements.csv (no sync) and its journal record (one fdatasync)
  Duration total{};     // the whole point loop, from one point's start to the next
  long points = 0;

  // The sequencer's own time: everything but ramp, settle and sampling (storage included).
  Duration overhead() const { return total - ramp - settle - sampling; }
  double overhead_ms_per_point() const;
  double storage_ms_per_point() const;
  SweepTiming& operator+=(const SweepTiming& other);
  // "200 points in 22.5 s: ramp 6.1 s, settle 6.0 s, sampling 9.4 s, sequencer 1.0 s (5.0 ms/point,
  // of which 4.1 ms the disk sync)"
  std::string describe() const;
};

}  // namespace helmcal::sequencer
