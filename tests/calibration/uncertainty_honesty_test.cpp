// Over many independent noise draws, the spread of each estimated constant must match the sigma
// the fit reports. 200 draws put the sample std within ~5 % (1 / sqrt(2 * 200)) of the truth, so
// a ratio outside 0.8-1.25 means the reported sigma is wrong, not unlucky.
#include <gtest/gtest.h>

#include <cmath>

#include "calibration/calibrate.hpp"
#include "simulated_data.hpp"

namespace helmcal::calibration {
namespace {

TEST(UncertaintyHonesty, SpreadOfEstimatesMatchesReportedSigma) {
  const int draws = 200;
  ParameterVector sum = ParameterVector::Zero(), sq = ParameterVector::Zero(),
                  sigma_sum = ParameterVector::Zero();
  for (int d = 0; d < draws; ++d) {
    testing::SimulationSpec spec;
    spec.seed = 1000 + d;
    spec.with_applied = false;
    const CalibrationReport r = calibrate(testing::simulate(spec), CalibrationOptions{});
    ASSERT_TRUE(r.fit.converged);
    const ParameterVector p = r.fit.constants.to_vector();
    sum += p;
    sq += p.cwiseProduct(p);
    sigma_sum += r.fit.sigma.to_vector();
  }
  const ParameterVector mean = sum / draws;
  const ParameterVector truth = Constants::paper_table1().to_vector();
  for (int i = 0; i < kParameterCount; ++i) {
    const double spread = std::sqrt((sq(i) - draws * mean(i) * mean(i)) / (draws - 1));
    const double reported = sigma_sum(i) / draws;
    EXPECT_GT(spread / reported, 0.8) << parameter_name(i);
    EXPECT_LT(spread / reported, 1.25) << parameter_name(i);
    // Unbiased: the mean of 200 estimates lies within 4 standard errors of the truth.
    EXPECT_LT(std::abs(mean(i) - truth(i)), 4.0 * spread / std::sqrt(draws)) << parameter_name(i);
  }
}

}  // namespace
}  // namespace helmcal::calibration
