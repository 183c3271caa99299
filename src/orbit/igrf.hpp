#pragma once
// The International Geomagnetic Reference Field: Schmidt semi-normalised spherical harmonics
// of the main field to degree 13 (IGRF-14, Alken et al. 2024, IAGA V-MOD), synthesised as the
// IAGA program igrf14syn does: coefficients linear in time between the 5-year epochs and
// extrapolated with the secular variation after 2025, reference radius 6371.2 km, geodetic
// input on WGS-84, field out in the geodetic north-east-down frame.
#include <Eigen/Core>

#include <string_view>
#include <vector>

namespace helmcal::orbit {

class Igrf {
 public:
  // The model in the SHC layout of data/IGRF14.shc. Throws InputError on a malformed table.
  static Igrf from_shc(std::string_view text, std::string_view source);
  // IGRF-14 as shipped with helmcal.
  static const Igrf& igrf14();

  double first_year() const { return epochs_.front(); }
  // igrf14syn accepts five years past the last epoch (at reduced accuracy); so does this.
  double last_year() const { return epochs_.back() + 5.0; }

  // The main field (nT) in geodetic north, east, down at a geodetic position; `decimal_year`
  // within [first_year, last_year] (throws InputError outside it).
  Eigen::Vector3d field_ned_nt(double decimal_year, double latitude_deg, double longitude_deg,
                               double altitude_km) const;

 private:
  int max_degree_ = 0;
  std::vector<double> epochs_;
  // coefficients_[epoch][k]: the g and h of degree n and order m in the SHC row order
  // (n = 1..N; m = 0, then g and h for each m = 1..n).
  std::vector<std::vector<double>> coefficients_;
};

}  // namespace helmcal::orbit
