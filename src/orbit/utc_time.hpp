#pragma once
// UTC instants as a Julian date split in a whole part and a fraction (the split keeps
// sub-millisecond resolution over decades), ISO 8601 in and out, and the calendar figures
// the orbit and field models need. UT1 is taken equal to UTC (|UT1-UTC| < 0.9 s: a few
// hundred metres of Earth rotation at the equator, well inside what a cage can show).
#include <string>
#include <string_view>

namespace helmcal::orbit {

struct UtcTime {
  double jd_whole = 0.0;     // a Julian date ending in .5 (midnight)
  double jd_fraction = 0.0;  // days since that midnight, [0, 1)

  double julian_date() const { return jd_whole + jd_fraction; }
  UtcTime plus_seconds(double seconds) const;
};

// Julian date of a proleptic Gregorian calendar instant (valid 1900-2100).
UtcTime utc_from_calendar(int year, int month, int day, int hour, int minute, double second);

// "2026-12-16T10:00:00Z", "2026-12-16T10:00:00.250Z", "2026-12-16 10:00:00" (UTC assumed).
// Throws InputError naming `what` and the expected form.
UtcTime parse_iso_utc(std::string_view text, std::string_view what);

// "2026-12-16T10:00:00.000Z", to the millisecond.
std::string format_iso_utc(const UtcTime& t);

// Year and its fraction, as IGRF counts time (2026.0 = 2026-01-01T00:00Z).
double decimal_year(const UtcTime& t);

// Days since t0 (b - a), without losing the fraction's precision.
double days_between(const UtcTime& a, const UtcTime& b);

// Greenwich mean sidereal time (IAU 1982, Vallado's gstime), radians in [0, 2pi).
double gmst_rad(const UtcTime& t);

}  // namespace helmcal::orbit
