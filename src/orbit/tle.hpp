#pragma once
// A NORAD two-line element set, read by column as Spacetrack Report #3 (Hoots & Roehrich
// 1980, appendix) and CelesTrak's "NORAD Two-Line Element Set Format" define it.
#include <string>
#include <string_view>

#include "orbit/utc_time.hpp"

namespace helmcal::orbit {

struct Tle {
  std::string catalog_number;
  UtcTime epoch;
  double bstar_per_earth_radius = 0.0;
  double inclination_deg = 0.0;
  double raan_deg = 0.0;
  double eccentricity = 0.0;
  double arg_perigee_deg = 0.0;
  double mean_anomaly_deg = 0.0;
  double mean_motion_rev_per_day = 0.0;
};

// Throws InputError naming `source` (a file name) and the line, the columns and what they
// should hold. The checksum (column 69) is checked when it is there.
Tle parse_tle(std::string_view line1, std::string_view line2, std::string_view source);

// The first element set in a file's text: an optional name line (line 0), then lines 1 and 2.
Tle parse_tle_text(std::string_view text, std::string_view source);

}  // namespace helmcal::orbit
