#include <gtest/gtest.h>

#include <cmath>

#include "calibration/calibrate.hpp"
#include "simulated_data.hpp"

namespace helmcal::calibration {
namespace {

TEST(Solvers, SgdReachesTheLmOptimumWhenRunLongEnough) {
  const auto samples = testing::simulate({});
  const CalibrationReport lm = calibrate(samples, CalibrationOptions{});
  CalibrationOptions o;
  o.solver = "sgd";
  o.max_epochs = 20000;
  const CalibrationReport sgd = calibrate(samples, o);
  EXPECT_EQ(sgd.fit.solver, "sgd");
  EXPECT_TRUE(sgd.fit.converged) << sgd.fit.stop_reason << " after " << sgd.fit.iterations;
  const ParameterVector a = lm.fit.constants.to_vector(), b = sgd.fit.constants.to_vector(),
                        s = lm.fit.sigma.to_vector();
  for (int i = 0; i < kParameterCount; ++i)
    EXPECT_LT(std::abs(a(i) - b(i)), 0.2 * s(i)) << parameter_name(i);
  // The learning curve of Fig. 2 no longer starts at the raw spread (~0.26): SGD starts from the
  // closed-form ellipsoid (closed_form_start.hpp), whose only error on this sensor is the cubic
  // it lacks, and refines that to the noise.
  ASSERT_GE(sgd.fit.history.size(), 2u);
  EXPECT_LT(sgd.fit.history.front().delta_std, 0.01);
  EXPECT_LE(sgd.fit.history.back().delta_std, sgd.fit.history.front().delta_std);
  EXPECT_LT(sgd.fit.history.back().delta_std, 0.002);
  EXPECT_NEAR(sgd.after.std_ut, lm.after.std_ut, 0.01 * lm.after.std_ut);
}

TEST(Solvers, LmConvergesInAFewIterations) {
  const CalibrationReport lm = calibrate(testing::simulate({}), CalibrationOptions{});
  EXPECT_TRUE(lm.fit.converged);
  EXPECT_LE(lm.fit.iterations, 15);
  EXPECT_EQ(lm.fit.history.size(), static_cast<std::size_t>(lm.fit.iterations + 1));
}

TEST(Solvers, SgdThatCannotConvergeSaysSo) {
  CalibrationOptions o;
  o.solver = "sgd";
  o.max_epochs = 3;
  const CalibrationReport r = calibrate(testing::simulate({}), o);
  EXPECT_FALSE(r.fit.converged);
  EXPECT_EQ(r.fit.iterations, 3);
  EXPECT_FALSE(r.verdict.accepted);

}

// A learning rate far past the plain rule's stability (alpha |dT/dk|^2 < 2) used to diverge; each
// step is now shortened to a stable one (solver_sgd.cpp, kSgdStableGain). With steps this long SGD
// settles only near the least-squares optimum (where, depends on rounding: a few of its sigma), so
// what is checked is that it did not diverge and corrects the data as well as lm, to noise.
TEST(Solvers, SgdShortensAStepThatWouldDiverge) {
  CalibrationOptions o;
  o.solver = "sgd";
  o.max_epochs = 100;
  o.learning_rate = 50.0;
  const CalibrationReport wild = calibrate(testing::simulate({}), o);
  EXPECT_EQ(wild.fit.stop_reason.find("diverged"), std::string::npos) << wild.fit.stop_reason;
  EXPECT_TRUE(wild.fit.constants.to_vector().allFinite());
  o.solver = "lm";
  const CalibrationReport lm = calibrate(testing::simulate({}), o);
  EXPECT_LT(wild.after.std_ut, 1.5 * lm.after.std_ut) << wild.after.std_ut << " against lm's " << lm.after.std_ut;
}

TEST(Solvers, HuberResistsOutliers) {
  auto samples = testing::simulate({});
  // Ten points spread over the sweep read 4 uT (50 noise sigmas) too strong: field glitches.
  for (std::size_t point = 0; point < 200; point += 20)
    for (std::size_t k = 0; k < 4; ++k) {
      Vec3& v = samples[point * 4 + k].reading_ut;
      v += 4.0 * v.normalized();
    }
  const CalibrationReport plain = calibrate(samples, CalibrationOptions{});
  CalibrationOptions robust;
  robust.huber = true;
  const CalibrationReport huber = calibrate(samples, robust);
  EXPECT_FALSE(plain.verdict.accepted);  // residual far above the floor
  const ParameterVector truth = Constants::paper_table1().to_vector();
  const ParameterVector p = plain.fit.constants.to_vector(), h = huber.fit.constants.to_vector();
  EXPECT_LT((h - truth).norm(), 0.5 * (p - truth).norm());
  const ParameterVector sigma = huber.fit.sigma.to_vector();
  for (int i = 0; i < kParameterCount; ++i)
    EXPECT_LT(std::abs(h(i) - truth(i)), 4.0 * sigma(i)) << parameter_name(i);
}

}  // namespace
}  // namespace helmcal::calibration
