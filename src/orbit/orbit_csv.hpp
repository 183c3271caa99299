#pragma once
// The text of `helmcal orbit`'s PROFILE.csv: '#' lines saying how it was made, then the header
//   t_s,time_utc,lat_deg,lon_deg,alt_km,b_north_ut,b_east_ut,b_down_ut,bx_ut,by_ut,bz_ut
// and one row per step. bx..bz, the body-frame field, are the profile columns `helmcal play`
// reads by name. Formatting only: the caller writes the file.
#include <string>
#include <string_view>
#include <vector>

#include "orbit/orbit_profile.hpp"

namespace helmcal::orbit {

inline constexpr std::string_view kOrbitCsvHeader =
    "t_s,time_utc,lat_deg,lon_deg,alt_km,b_north_ut,b_east_ut,b_down_ut,bx_ut,by_ut,bz_ut";

// `comments`: lines written first, each prefixed with "# ".
std::string format_orbit_csv(const std::vector<ProfileRow>& rows, const std::vector<std::string>& comments);

}  // namespace helmcal::orbit
