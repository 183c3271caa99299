#include <gtest/gtest.h>

#include "calibration/acceptance.hpp"
#include "calibration/calibrate.hpp"
#include "calibration/sphere_points.hpp"
#include "common/error.hpp"
#include "simulated_data.hpp"

namespace helmcal::calibration {
namespace {

FitResult good_fit() {
  FitResult f;
  f.converged = true;
  f.constants = Constants::paper_table1();
  f.sigma.B = Vec3::Constant(0.001);
  return f;
}

bool mentions(const Verdict& v, const std::string& word) {
  for (const auto& r : v.reasons)
    if (r.find(word) != std::string::npos) return true;
  return false;
}

TEST(Acceptance, AGoodFitOverTheSphereIsAccepted) {
  const Verdict v = judge(good_fit(), equal_area_points(200), 1.0);
  EXPECT_TRUE(v.accepted);
  EXPECT_TRUE(v.reasons.empty());
}

TEST(Acceptance, EachBoundGivesItsReason) {
  const auto sphere = equal_area_points(200);
  FitResult f = good_fit();
  f.constants.B.y() = 2.5;
  EXPECT_TRUE(mentions(judge(f, sphere, 1.0), "scale By"));
  f = good_fit();
  f.constants.C.z() = -0.2;
  EXPECT_TRUE(mentions(judge(f, sphere, 1.0), "cubic Cz"));
  f = good_fit();
  f.constants.A.x() = 12.0;
  EXPECT_TRUE(mentions(judge(f, sphere, 1.0), "offset Ax"));
  f = good_fit();
  f.constants.O_zx = 0.3;
  EXPECT_TRUE(mentions(judge(f, sphere, 1.0), "orthogonality Ozx"));
  EXPECT_TRUE(mentions(judge(good_fit(), sphere, 4.0), "noise floor"));
  f = good_fit();
  f.converged = false;
  f.stop_reason = "epoch cap";
  EXPECT_TRUE(mentions(judge(f, sphere, 1.0), "did not converge"));
  f = good_fit();
  f.constants.B.x() = std::nan("");
  EXPECT_TRUE(mentions(judge(f, sphere, 1.0), "diverged"));
}

TEST(Acceptance, CollapseToAPatchIsRejected) {
  std::vector<Vec3> patch;
  for (const Vec3& d : equal_area_points(200)) patch.push_back(Vec3(1, 0, 0) + 0.05 * d);
  const Verdict v = judge(good_fit(), patch, 1.0);
  EXPECT_FALSE(v.accepted);
  EXPECT_TRUE(mentions(v, "patch"));
  EXPECT_NEAR(smallest_spread(equal_area_points(2000)), 1.0 / std::sqrt(3.0), 0.01);
}

TEST(Acceptance, DataOnOneCapOfTheSphereAreRejectedNotTrusted) {
  // Only directions within ~25 deg of +z: the constants are barely determined.
  std::vector<Vec3> cap;
  for (const Vec3& d : equal_area_points(2000))
    if (d.z() > 0.9) cap.push_back(d);
  testing::SimulationSpec spec;
  const CalibrationReport r = calibrate(testing::simulate(spec, cap), CalibrationOptions{});
  EXPECT_FALSE(r.verdict.accepted);
}

TEST(Acceptance, TooFewPointsIsBadInput) {
  testing::SimulationSpec spec;
  const auto few = testing::simulate(spec, equal_area_points(12));
  EXPECT_THROW(calibrate(few, CalibrationOptions{}), InputError);
  EXPECT_THROW(calibrate({}, CalibrationOptions{}), InputError);
  CalibrationOptions bad;
  bad.solver = "adam";
  EXPECT_THROW(calibrate(testing::simulate({}), bad), InputError);
}

}  // namespace
}  // namespace helmcal::calibration
