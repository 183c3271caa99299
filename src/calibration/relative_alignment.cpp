#include "calibration/relative_alignment.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "calibration/rotation.hpp"
#include "calibration/vector_fit.hpp"

namespace helmcal::calibration {

std::vector<Vec3> corrected_fixture_ut(const VectorReport& vector, const std::vector<Vec3>& raw_ut,
                                       double field_ut) {
  std::vector<Vec3> out;
  out.reserve(raw_ut.size());
  for (const Vec3& raw : raw_ut)
    out.push_back(apply_vector(vector.fit.constants, vector.rotation, raw / field_ut) * field_ut);
  return out;
}

PairResidual pair_residual(const std::vector<Vec3>& a_fixture_ut, const std::vector<Vec3>& b_fixture_ut) {
  if (a_fixture_ut.size() != b_fixture_ut.size())
    throw std::invalid_argument("pair_residual: the two sensors' corrected vectors are not the same points (" +
                                std::to_string(a_fixture_ut.size()) + " and " +
                                std::to_string(b_fixture_ut.size()) + ")");
  PairResidual out;
  out.per_point_ut.reserve(a_fixture_ut.size());
  double sq = 0.0;
  for (std::size_t i = 0; i < a_fixture_ut.size(); ++i) {
    const double d = (a_fixture_ut[i] - b_fixture_ut[i]).norm();
    out.per_point_ut.push_back(d);
    sq += d * d;
    out.max_ut = std::max(out.max_ut, d);
  }
  if (!a_fixture_ut.empty()) out.rms_ut = std::sqrt(sq / static_cast<double>(a_fixture_ut.size()));
  return out;
}

RelativeAlignment relative_alignment(const AlignmentSensor& a, const AlignmentSensor& b) {
  constexpr double kDeg = 180.0 / std::numbers::pi;
  RelativeAlignment out;
  out.sensor_a = a.name;
  out.sensor_b = b.name;
  out.rotation = a.rotation.transpose() * b.rotation;
  const Vec3 w = rotation_log(out.rotation);
  out.angle_deg = w.norm() * kDeg;
  out.axis = w.norm() > 0.0 ? Vec3(w.normalized()) : Vec3::Zero();
  out.covariance_rad2 =
      a.rotation.transpose() * (a.rotation_covariance_rad2 + b.rotation_covariance_rad2) * a.rotation;
  out.sigma_deg = out.covariance_rad2.diagonal().cwiseMax(0.0).cwiseSqrt() * kDeg;
  // A fit that could not tell its rotation: say so rather than report a sigma of 0.
  if (!out.covariance_rad2.allFinite()) out.sigma_deg.setConstant(std::numeric_limits<double>::quiet_NaN());
  if (!a.corrected_fixture_ut.empty() && !b.corrected_fixture_ut.empty())
    out.residual = pair_residual(a.corrected_fixture_ut, b.corrected_fixture_ut);
  return out;
}

std::vector<RelativeAlignment> relative_alignments(const std::vector<AlignmentSensor>& sensors) {
  std::vector<RelativeAlignment> out;
  for (std::size_t i = 0; i < sensors.size(); ++i)
    for (std::size_t j = i + 1; j < sensors.size(); ++j)
      out.push_back(relative_alignment(sensors[i], sensors[j]));
  return out;
}

}  // namespace helmcal::calibration
