#pragma once
// SGP4, the near-Earth propagator of NORAD element sets, written from Spacetrack Report #3
// (Hoots & Roehrich 1980) as revised by Vallado, Crawford, Hujsak & Kelso, "Revisiting
// Spacetrack Report #3", AIAA 2006-6753: WGS-72 constants, the "improved" operation mode
// (IAU-82 GMST at epoch), the perigee-dependent s and q0 of the drag model, the simplified
// drag equations below 220 km perigee, and the corrected Kepler iteration.
//
// Deep-space element sets (period >= 225 min, the SDP4 branch of the same report: lunar-solar
// and resonance terms) are refused with a clear message rather than propagated wrongly.
#include <Eigen/Core>

#include "orbit/tle.hpp"

namespace helmcal::orbit {

struct TemeState {
  Eigen::Vector3d position_km;
  Eigen::Vector3d velocity_km_s;
};

class Sgp4 {
 public:
  // Throws InputError for a deep-space or unusable element set.
  explicit Sgp4(const Tle& tle);

  // The TEME state `minutes` after the element set's epoch. Throws JobError when the
  // satellite has decayed or the elements have become meaningless at that time (the
  // report's error codes 1, 4 and 6), naming the minute.
  TemeState propagate(double minutes_since_epoch) const;

  const Tle& tle() const { return tle_; }

 private:
  Tle tle_;
  // Elements at epoch, in the report's units (Earth radii, radians, minutes).
  double inclo_, nodeo_, ecco_, argpo_, mo_, bstar_, no_unkozai_;
  // Initialised once (sgp4init).
  bool isimp_ = false;
  double aycof_, con41_, cc1_, cc4_, cc5_, d2_, d3_, d4_, delmo_, eta_, argpdot_, omgcof_, sinmao_,
      t2cof_, t3cof_, t4cof_, t5cof_, x1mth2_, x7thm1_, mdot_, nodedot_, xlcof_, xmcof_, nodecf_;
};

}  // namespace helmcal::orbit
