#include "orbit/orbit_csv.hpp"

#include <fmt/format.h>

namespace helmcal::orbit {

std::string format_orbit_csv(const std::vector<ProfileRow>& rows, const std::vector<std::string>& comments) {
  fmt::memory_buffer out;
  for (const std::string& c : comments) fmt::format_to(std::back_inserter(out), "# {}\n", c);
  fmt::format_to(std::back_inserter(out), "{}\n", kOrbitCsvHeader);
  // 1 ms in time, ~0.1 m in position, 0.01 nT in field: below anything a cage or a model resolves.
  for (const ProfileRow& r : rows) {
    fmt::format_to(std::back_inserter(out), "{:.3f},{},{:.6f},{:.6f},{:.4f},{:.5f},{:.5f},{:.5f},{:.5f},{:.5f},{:.5f}\n",
                   r.t_s, format_iso_utc(r.time), r.where.latitude_deg, r.where.longitude_deg,
                   r.where.altitude_km, r.b_ned_ut.x(), r.b_ned_ut.y(), r.b_ned_ut.z(), r.b_body_ut.x(),
                   r.b_body_ut.y(), r.b_body_ut.z());
  }
  return fmt::to_string(out);
}

}  // namespace helmcal::orbit
