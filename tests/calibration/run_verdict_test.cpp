// judge_run: the verdict a run's report leads with, from the fit, the run's end and the checks.
#include <gtest/gtest.h>

#include "calibration/acceptance.hpp"

namespace helmcal::calibration {
namespace {

const Verdict kAccepted{true, {}};
const Verdict kRejected{false, {"residual 9.1 times the noise floor: check the fixture"}};

TEST(RunVerdict, AnAcceptedFitOfAFinishedRunIsAccepted) {
  const RunVerdict v = judge_run(kAccepted, "done", "", {{"verification", true, "0.01 uT"}});
  EXPECT_EQ(v.level, RunVerdictLevel::accepted);
  EXPECT_EQ(v.title, "ACCEPTED: calibration within bounds");
  EXPECT_TRUE(v.reasons.empty());
}

TEST(RunVerdict, ARejectedFitKeepsItsReasonsAndStaysRejected) {
  const RunVerdict v = judge_run(kRejected, "aborted", "Ctrl-C", {{"verification", false, "0.5 uT"}});
  EXPECT_EQ(v.level, RunVerdictLevel::rejected);
  EXPECT_EQ(v.title, "REJECTED: do not fly these constants");
  const std::vector<std::string> expected = {kRejected.reasons[0], "run aborted: Ctrl-C",
                                             "check verification failed: 0.5 uT"};
  EXPECT_EQ(v.reasons, expected);
}

TEST(RunVerdict, AnAcceptedFitOfAnUnfinishedRunOnlyWarns) {
  const RunVerdict v = judge_run(kAccepted, "failed", "sensor: no answer", {});
  EXPECT_EQ(v.level, RunVerdictLevel::warning);
  EXPECT_EQ(v.title, "ACCEPTED fit, but the run failed");
  EXPECT_EQ(v.reasons, std::vector<std::string>{"run failed: sensor: no answer"});
}

TEST(RunVerdict, AFailedFieldCheckTurnsAnAcceptanceIntoAWarning) {
  const RunVerdict v = judge_run(kAccepted, "done", "", {{"earth_field_magnitude", false, ""}});
  EXPECT_EQ(v.level, RunVerdictLevel::warning);
  EXPECT_EQ(v.title, "ACCEPTED fit, but a field check failed");
  EXPECT_EQ(v.reasons, std::vector<std::string>{"check earth_field_magnitude failed"});
}

TEST(RunVerdict, ARunThatFailedBeforeCalibratingIsARejection) {
  const RunVerdict v = judge_run(std::nullopt, "failed", "coil supply: no answer", {});
  EXPECT_EQ(v.level, RunVerdictLevel::rejected);
  EXPECT_EQ(v.title, "RUN failed: no calibration");
  const std::vector<std::string> expected = {"calibration.json is missing or unreadable",
                                             "run failed: coil supply: no answer"};
  EXPECT_EQ(v.reasons, expected);
}

TEST(RunVerdict, NoCalibrationAndNoRunSaysSo) {
  const RunVerdict v = judge_run(std::nullopt, "", "", {});
  EXPECT_EQ(v.level, RunVerdictLevel::no_calibration);
  EXPECT_EQ(v.title, "NO CALIBRATION in this folder");
}

}  // namespace
}  // namespace helmcal::calibration
