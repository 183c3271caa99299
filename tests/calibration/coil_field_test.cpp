// Biot-Savart of the cage's coil pairs against textbook fields and Maxwell's equations.
#include "calibration/coil_field.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <Eigen/SVD>
#include <cmath>

namespace helmcal::calibration {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kMu0Ut = 4.0e-7 * kPi * 1e6;  // uT m / A

CoilAxisGeometry round_pair(double radius_m, double spacing_m) { return {CoilShape::round, 2.0 * radius_m, spacing_m}; }

// mu0 N I R^2 / 2 * sum over the two loops of (R^2 + (z -+ d/2)^2)^(-3/2), N I = 1 A.
double textbook_round_pair_axis_ut(double r, double d, double z) {
  auto one = [r](double dz) { return std::pow(r * r + dz * dz, -1.5); };
  return kMu0Ut * r * r / 2.0 * (one(z - d / 2) + one(z + d / 2));
}

TEST(CoilField, RoundPairOnItsAxisIsTheTextbookField) {
  const double r = 0.6;
  const double d = 0.45;
  for (int axis = 0; axis < 3; ++axis) {
    for (double t : {0.0, 0.05, -0.13, 0.3, 0.9}) {
      Vec3 p = Vec3::Zero();
      p[axis] = t;
      const Vec3 b = pair_field_ut_per_ampere_turn(round_pair(r, d), axis, p);
      const double want = textbook_round_pair_axis_ut(r, d, t);
      EXPECT_NEAR(b[axis], want, 1e-9 * want) << "axis " << axis << " at " << t;
      EXPECT_NEAR(b[(axis + 1) % 3], 0.0, 1e-12 * want);
      EXPECT_NEAR(b[(axis + 2) % 3], 0.0, 1e-12 * want);
    }
  }
}

TEST(CoilField, SquareLoopCentreFieldIsTheTextbookField) {
  // One loop alone: a pair with both coils in one plane is two turns there.
  const double a = 0.8;
  const CoilAxisGeometry both_at_centre{CoilShape::square, a, 0.0};
  const Vec3 b = pair_field_ut_per_ampere_turn(both_at_centre, 2, Vec3::Zero());
  const double one_loop = 2.0 * std::sqrt(2.0) * kMu0Ut / (kPi * a);
  EXPECT_NEAR(b.z(), 2.0 * one_loop, 1e-12 * one_loop);
  EXPECT_NEAR(b.head<2>().norm(), 0.0, 1e-12 * one_loop);
}

TEST(CoilField, SquareLoopOnItsAxisIsTheTextbookField) {
  // B(z) = mu0 I a^2 / (2 pi (z^2 + a^2/4) sqrt(z^2 + a^2/2)) for one square loop of side a.
  const double a = 1.0;
  const double z = 0.37;
  const CoilAxisGeometry both_at_centre{CoilShape::square, a, 0.0};
  const double want = 2.0 * kMu0Ut * a * a / (2.0 * kPi * (z * z + a * a / 4) * std::sqrt(z * z + a * a / 2));
  const Vec3 b = pair_field_ut_per_ampere_turn(both_at_centre, 0, Vec3(z, 0, 0));
  EXPECT_NEAR(b.x(), want, 1e-9 * want);
}

double axis_curvature(const CoilAxisGeometry& pair, double h) {
  auto bz = [&](double z) { return pair_field_ut_per_ampere_turn(pair, 2, Vec3(0, 0, z)).z(); };
  return (bz(h) + bz(-h) - 2.0 * bz(0)) / (h * h) / bz(0);
}

TEST(CoilField, HelmholtzSpacingIsFlatAtTheCentre) {
  const double r = 0.5;
  const double h = 1e-3;
  // d = R: the second derivative vanishes (the fourth-order term leaves ~1e-6 at this step).
  EXPECT_LT(std::abs(axis_curvature(round_pair(r, r), h)) * r * r, 1e-5);
  // Closer or wider pairs are curved by a sizeable fraction of the field per R^2.
  EXPECT_GT(std::abs(axis_curvature(round_pair(r, 0.7 * r), h)) * r * r, 0.1);
  EXPECT_GT(std::abs(axis_curvature(round_pair(r, 1.3 * r), h)) * r * r, 0.1);
  // The square pair's Helmholtz spacing: 0.5445 side.
  EXPECT_LT(std::abs(axis_curvature({CoilShape::square, 1.0, 0.5445}, h)), 1e-3);
  EXPECT_GT(std::abs(axis_curvature({CoilShape::square, 1.0, 0.45}, h)), 0.1);
}

CoilGeometry test_cage() {
  CoilGeometry g;
  g.axes[0] = {CoilShape::square, 1.0, 0.545};
  g.axes[1] = {CoilShape::round, 0.95, 0.5};
  g.axes[2] = {CoilShape::square, 0.9, 0.46};
  return g;
}

TEST(CoilField, OffAxisFieldIsFreeOfDivergenceAndCurl) {
  // Away from the wires the field is a gradient of a harmonic potential: div B = 0, curl B = 0.
  // This checks the off-axis field of both shapes, which no textbook formula gives.
  const Vec3 p(0.11, -0.07, 0.16);
  const double h = 1e-4;
  const CoilGeometry g = test_cage();
  for (int axis = 0; axis < 3; ++axis) {
    const auto& pair = g.axes[static_cast<std::size_t>(axis)];
    Eigen::Matrix3d jac;  // jac(i, k) = dB_i / dx_k
    for (int k = 0; k < 3; ++k) {
      Vec3 step = Vec3::Zero();
      step[k] = h;
      jac.col(k) = (pair_field_ut_per_ampere_turn(pair, axis, p + step) -
                    pair_field_ut_per_ampere_turn(pair, axis, p - step)) / (2 * h);
    }
    const double scale = jac.norm();
    ASSERT_GT(scale, 0.0);
    EXPECT_LT(std::abs(jac.trace()) / scale, 1e-6) << "axis " << axis;
    EXPECT_LT((jac - jac.transpose()).norm() / scale, 1e-6) << "axis " << axis;
  }
}

TEST(CoilField, TheNearAxisExpansionMeetsTheExactField) {
  // Just inside and just outside the radius where the round loop changes method, 1e-4 R: the
  // field must not jump. Between the two points B_z changes by ~1e-10 of itself (a wrong or
  // missing rho^2 term would jump by ~2e-9 to 4e-9), B_rho / rho by ~1e-8.
  const CoilAxisGeometry pair = round_pair(0.5, 0.5);
  const double rho_in = 0.5 * 0.99e-4;
  const double rho_out = 0.5 * 1.01e-4;
  for (double z : {0.1, -0.2, 0.3}) {
    const Vec3 inside = pair_field_ut_per_ampere_turn(pair, 2, Vec3(rho_in, 0, z));
    const Vec3 outside = pair_field_ut_per_ampere_turn(pair, 2, Vec3(rho_out, 0, z));
    EXPECT_LT(std::abs(inside.z() - outside.z()) / outside.z(), 1e-9) << "z " << z;
    const double slope_in = inside.x() / rho_in;
    const double slope_out = outside.x() / rho_out;
    EXPECT_LT(std::abs(slope_in - slope_out) / std::abs(slope_out), 1e-6) << "z " << z;
  }
}

TEST(CoilField, ShapeMatrixIsTheIdentityAtTheCentre) {
  const Mat3 s = coil_shape_matrix(test_cage(), Vec3::Zero());
  EXPECT_LT((s - Mat3::Identity()).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_EQ(field_departure_ppm(test_cage(), Vec3::Zero()), 0.0);
}

TEST(CoilField, CoilMatrixAtTheCentreIsTheCentreMatrixAndElsewhereEachPairsShape) {
  Mat3 k;
  k << 40.3, 0.35, -0.2, -0.25, 39.6, 0.3, 0.15, -0.3, 40.8;
  EXPECT_EQ(coil_matrix_at(test_cage(), k, Vec3::Zero()), k);
  const Vec3 p(0.02, 0.05, -0.08);
  const Mat3 kp = coil_matrix_at(test_cage(), k, p);
  EXPECT_GT((kp - k).norm(), 1e-4);  // the field does change off-centre
  // With a diagonal centre matrix, column j is pair j's Biot-Savart field scaled to K(j, j).
  const Mat3 diag = k.diagonal().asDiagonal();
  const Mat3 kd = coil_matrix_at(test_cage(), diag, p);
  const CoilGeometry cage = test_cage();  // a reference into the temporary would dangle
  for (int j = 0; j < 3; ++j) {
    const CoilAxisGeometry& pair = cage.axes[static_cast<std::size_t>(j)];
    const Vec3 b = pair_field_ut_per_ampere_turn(pair, j, p);
    const double b0 = pair_field_ut_per_ampere_turn(pair, j, Vec3::Zero())[j];
    EXPECT_LT((kd.col(j) - b * (diag(j, j) / b0)).norm(), 1e-12 * diag(j, j));
  }
  // The departure is that of K(p) K(0)^-1 from the identity, for any centre matrix.
  const Mat3 rel = kp * k.inverse() - Mat3::Identity();
  const double largest = Eigen::JacobiSVD<Mat3>(rel).singularValues()[0];
  EXPECT_NEAR(field_departure_ppm(test_cage(), p), 1e6 * largest, 1e-6 * 1e6 * largest);
}

TEST(CoilField, DepartureIsSymmetricAndGrowsAwayFromTheCentre) {
  const CoilGeometry g = test_cage();
  const Vec3 p(0.03, -0.04, 0.08);
  const double here = field_departure_ppm(g, p);
  EXPECT_GT(here, 1.0);
  EXPECT_NEAR(field_departure_ppm(g, -p), here, 1e-9 * here);
  EXPECT_GT(field_departure_ppm(g, 2.0 * p), here);
  EXPECT_LT(field_departure_ppm(g, 0.5 * p), here);
}

}  // namespace
}  // namespace helmcal::calibration
