#pragma once
// The 12 constants of the paper's inverse model, eq. (2.1), in the paper's normalised units
// (field divided by its magnitude, so 60 uT -> 1):
//   x~ = Cx x^3 + Bx x + Ax
//   y~ = Cy y^3 + By y + Ay + Oyx x
//   z~ = Cz z^3 + Bz z + Az + Ozy y + Ozx x
#include <Eigen/Core>

namespace helmcal::calibration {

using Vec3 = Eigen::Vector3d;

inline constexpr int kParameterCount = 12;
using ParameterVector = Eigen::Matrix<double, kParameterCount, 1>;
using ParameterMatrix = Eigen::Matrix<double, kParameterCount, kParameterCount>;

struct Constants {
  Vec3 C = Vec3::Zero();      // cubic (linearity) per axis
  Vec3 B = Vec3::Ones();      // scale (multiplicative) per axis
  Vec3 A = Vec3::Zero();      // offset (additive) per axis, normalised
  double O_yx = 0.0;          // orthogonality: y~ picks up x
  double O_zy = 0.0;          // z~ picks up y
  double O_zx = 0.0;          // z~ picks up x

  // Parameter order used by solvers, covariance and correlation:
  // Cx Cy Cz Bx By Bz Ax Ay Az Oyx Ozy Ozx.
  ParameterVector to_vector() const;
  static Constants from_vector(const ParameterVector& p);

  // The paper's start point: C = 0, B = 1, A = 0, O = 0.
  static Constants identity() { return {}; }
  // Table I of the paper: the constants found for the skCUBE HMC5883L.
  static Constants paper_table1();
};

// Names in parameter order, for tables and JSON ("Cx", ..., "Ozx").
const char* parameter_name(int index);

}  // namespace helmcal::calibration
