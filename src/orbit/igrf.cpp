#include "orbit/igrf.hpp"
#include "orbit/angles.hpp"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <numbers>
#include <sstream>
#include <string>

#include "common/error.hpp"
#include "orbit/earth_frames.hpp"
#include "orbit/igrf14_table.hpp"

namespace helmcal::orbit {
namespace {

constexpr double kReferenceRadiusKm = 6371.2;  // IGRF's geomagnetic reference radius
constexpr int kMaxDegree = 13;

std::vector<double> numbers_of(const std::string& line) {
  std::vector<double> values;
  std::istringstream in(line);
  std::string token;
  while (in >> token) {
    char* end = nullptr;
    const double v = std::strtod(token.c_str(), &end);
    if (end != token.c_str() + token.size()) return {};
    values.push_back(v);
  }
  return values;
}

}  // namespace

Igrf Igrf::from_shc(std::string_view text, std::string_view source) {
  Igrf model;
  std::istringstream in{std::string(text)};
  std::string line;
  int line_number = 0;
  int epoch_count = 0;
  const auto bad = [&](std::string_view what) {
    return InputError(fmt::format("{}:{}: {}; the table must be in the SHC layout of IAGA's "
                                  "IGRF14.shc",
                                  source, line_number, what));
  };
  int expected_n = 1, expected_m = 0;
  bool expect_h = false;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#') continue;
    const std::vector<double> values = numbers_of(line);
    if (values.empty()) throw bad("not a row of numbers");
    if (epoch_count == 0) {
      // nmin nmax N order step start end
      if (values.size() != 7 || values[0] != 1 || values[1] < 1 || values[1] > kMaxDegree ||
          values[2] < 2) {
        throw bad("the header must be 'nmin nmax epochs order step first last' with nmin 1, "
                  "nmax <= 13 and two epochs or more");
      }
      model.max_degree_ = static_cast<int>(values[1]);
      epoch_count = static_cast<int>(values[2]);
      model.coefficients_.assign(epoch_count, {});
      continue;
    }
    if (model.epochs_.empty()) {
      if (static_cast<int>(values.size()) != epoch_count) throw bad("the epoch line has the wrong count");
      for (std::size_t i = 1; i < values.size(); ++i) {
        if (values[i] <= values[i - 1]) throw bad("the epochs must increase");
      }
      model.epochs_ = values;
      continue;
    }
    if (static_cast<int>(values.size()) != epoch_count + 2 || values[0] != expected_n ||
        values[1] != expected_m) {
      throw bad(fmt::format("expected the row of n={} m={} with {} values", expected_n, expected_m,
                            epoch_count));
    }
    for (int e = 0; e < epoch_count; ++e) model.coefficients_[e].push_back(values[e + 2]);
    // Row order: (n,0) g; then (n,m) g, (n,m) h for m = 1..n.
    if (expected_m > 0 && !expect_h) {
      expect_h = true;
    } else {
      expect_h = false;
      if (++expected_m > expected_n) {
        ++expected_n;
        expected_m = 0;
      }
    }
  }
  const std::size_t count = static_cast<std::size_t>(model.max_degree_ * (model.max_degree_ + 2));
  if (model.epochs_.empty() || model.coefficients_.front().size() != count) {
    ++line_number;
    throw bad(fmt::format("the table ends before its {} coefficients per epoch", count));
  }
  return model;
}

const Igrf& Igrf::igrf14() {
  static const Igrf model = from_shc(igrf14_shc_text(), "IGRF14.shc (built in)");
  return model;
}

Eigen::Vector3d Igrf::field_ned_nt(double year, double latitude_deg, double longitude_deg,
                                   double altitude_km) const {
  if (!(year >= first_year() && year <= last_year())) {
    throw InputError(fmt::format("IGRF-14 covers {:.1f} to {:.1f}; {:.3f} is outside it", first_year(),
                                 last_year(), year));
  }
  // Coefficients at `year`: linear between the epochs, the last segment extended (past 2025
  // that is the 2025 model plus the secular variation, since the 2030 column is built from it).
  std::size_t seg = 0;
  while (seg + 2 < epochs_.size() && year >= epochs_[seg + 1]) ++seg;
  const double w = (year - epochs_[seg]) / (epochs_[seg + 1] - epochs_[seg]);
  const std::vector<double>& c0 = coefficients_[seg];
  const std::vector<double>& c1 = coefficients_[seg + 1];

  // Geocentric spherical position of the geodetic point.
  const Geodetic g{latitude_deg, longitude_deg, altitude_km};
  const Eigen::Vector3d r_ecef = geodetic_to_ecef(g);
  const double p = std::hypot(r_ecef.x(), r_ecef.y());
  const double r = r_ecef.norm();
  const double cos_theta = r_ecef.z() / r;  // theta: geocentric colatitude
  const double sin_theta = std::max(p / r, 1e-12);
  const double phi = longitude_deg * kDegToRad;

  // Schmidt semi-normalised P_n^m(cos theta) and dP/dtheta by the standard recursions.
  const int nmax = max_degree_;
  std::array<std::array<double, kMaxDegree + 1>, kMaxDegree + 1> P{}, dP{};
  P[0][0] = 1.0;
  for (int n = 1; n <= nmax; ++n) {
    for (int m = 0; m <= n; ++m) {
      if (n == m) {
        const double k = n == 1 ? 1.0 : std::sqrt((2.0 * n - 1.0) / (2.0 * n));
        P[n][n] = k * sin_theta * P[n - 1][n - 1];
        dP[n][n] = k * (sin_theta * dP[n - 1][n - 1] + cos_theta * P[n - 1][n - 1]);
      } else {
        const double root = std::sqrt(static_cast<double>(n * n - m * m));
        const double prev = n >= 2 ? std::sqrt(static_cast<double>((n - 1) * (n - 1) - m * m)) : 0.0;
        const double p2 = n - 2 >= m ? P[n - 2][m] : 0.0;
        const double dp2 = n - 2 >= m ? dP[n - 2][m] : 0.0;
        P[n][m] = ((2.0 * n - 1.0) * cos_theta * P[n - 1][m] - prev * p2) / root;
        dP[n][m] = ((2.0 * n - 1.0) * (cos_theta * dP[n - 1][m] - sin_theta * P[n - 1][m]) - prev * dp2) / root;
      }
    }
  }

  // B = -grad V, V = a sum (a/r)^(n+1) sum (g cos m phi + h sin m phi) P_n^m.
  double north = 0.0, east = 0.0, down = 0.0;
  const double ratio = kReferenceRadiusKm / r;
  double ratio_power = ratio * ratio;  // (a/r)^(n+2), starting at n = 1 below
  std::size_t k = 0;
  for (int n = 1; n <= nmax; ++n) {
    ratio_power *= ratio;
    for (int m = 0; m <= n; ++m) {
      const double gnm = c0[k] + w * (c1[k] - c0[k]);
      ++k;
      double hnm = 0.0;
      if (m > 0) {
        hnm = c0[k] + w * (c1[k] - c0[k]);
        ++k;
      }
      const double cm = std::cos(m * phi), sm = std::sin(m * phi);
      const double radial_term = gnm * cm + hnm * sm;
      north += ratio_power * radial_term * dP[n][m];
      east += ratio_power * m * (gnm * sm - hnm * cm) * P[n][m];
      down -= ratio_power * (n + 1) * radial_term * P[n][m];
    }
  }
  east /= sin_theta;

  // Turn geocentric north/down into geodetic: the two verticals differ by the angle between
  // the geodetic and the geocentric latitude.
  const double delta = latitude_deg * kDegToRad - std::atan2(r_ecef.z(), p);
  const double cd = std::cos(delta), sd = std::sin(delta);
  return {north * cd + down * sd, east, down * cd - north * sd};
}

}  // namespace helmcal::orbit
