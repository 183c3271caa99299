#pragma once
// A two-body (Keplerian) orbit from classical elements, for profiles without a TLE. No J2,
// no drag: over a playback of minutes to hours the node drifts by well under a degree.
#include "orbit/sgp4.hpp"
#include "orbit/utc_time.hpp"

namespace helmcal::orbit {

struct KeplerElements {
  double semi_major_axis_km = 0.0;
  double eccentricity = 0.0;
  double inclination_deg = 0.0;
  double raan_deg = 0.0;
  double arg_perigee_deg = 0.0;
  double mean_anomaly_deg = 0.0;  // at the epoch
  UtcTime epoch;
};

class KeplerOrbit {
 public:
  // Throws InputError naming the element that is out of range.
  explicit KeplerOrbit(const KeplerElements& elements);
  // The state `seconds` after the epoch, in the inertial frame of the elements (taken as TEME).
  TemeState propagate_seconds(double seconds_since_epoch) const;
  const KeplerElements& elements() const { return elements_; }

 private:
  KeplerElements elements_;
  double mean_motion_rad_s_ = 0.0;
};

}  // namespace helmcal::orbit
