// `ambient:` of a procedure: read in both forms, mistakes located; a point is flagged when its
// ambient change from the baseline, or its movement within the point, passes the threshold; the
// verdict's reason names the ambient change, and there is none without flagged points.
#include <gtest/gtest.h>

#include "common/error.hpp"
#include "sequencer/ambient_watch.hpp"

namespace helmcal::sequencer {
namespace ambient_watch_test {

std::string policy_error_of(const std::string& text) {
  try {
    (void)parse_ambient_policy("p.yaml", YAML::Load(text));
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(AmbientWatch, BothFormsReadAndMistakesAreLocated) {
  EXPECT_EQ(parse_ambient_policy("p.yaml", YAML::Load("watch")).mode, AmbientPolicy::Mode::watch);
  EXPECT_EQ(parse_ambient_policy("p.yaml", YAML::Load("off")).mode, AmbientPolicy::Mode::off);
  const AmbientPolicy p = parse_ambient_policy("p.yaml", YAML::Load("{mode: watch, threshold_ut: 0.25}"));
  EXPECT_EQ(p.mode, AmbientPolicy::Mode::watch);
  EXPECT_DOUBLE_EQ(p.threshold_ut, 0.25);
  EXPECT_DOUBLE_EQ(parse_ambient_policy("p.yaml", YAML::Load("{mode: watch}")).threshold_ut, AmbientPolicy{}.threshold_ut);
  EXPECT_NE(policy_error_of("wach").find("p.yaml:1:1: ambient must be watch, cancel or off (got 'wach')"), std::string::npos);
  EXPECT_NE(policy_error_of("mode: watch\nthreshold_ut: -1\n").find("p.yaml:2:15"), std::string::npos);
  EXPECT_NE(policy_error_of("{threshold_ut: 0.2}").find("ambient.mode is missing"), std::string::npos);
  EXPECT_NE(policy_error_of("{mode: watch, limit_ut: 1}").find("unknown key 'limit_ut' in ambient"), std::string::npos);
}

TEST(AmbientWatch, RemeasureIsReadForWatchAndRefusedElsewhere) {
  EXPECT_EQ(parse_ambient_policy("p.yaml", YAML::Load("watch")).remeasure, 0);
  EXPECT_EQ(parse_ambient_policy("p.yaml", YAML::Load("{mode: watch, remeasure: 2}")).remeasure, 2);
  EXPECT_NE(policy_error_of("{mode: cancel, remeasure: 1}").find("remeasure is for mode: watch"), std::string::npos)
      << policy_error_of("{mode: cancel, remeasure: 1}");
  EXPECT_NE(policy_error_of("{mode: watch, remeasure: 11}").find("p.yaml:1:"), std::string::npos);
}

TEST(AmbientWatch, APointIsFlaggedByItsChangeOrByItsMovement) {
  EXPECT_FALSE(ambient_flagged({"initial", 1, Vec3(0.1, 0.1, 0.1), 0.05}, 0.3));
  EXPECT_TRUE(ambient_flagged({"initial", 2, Vec3(0.0, 0.27, 0.36), 0.0}, 0.3));  // inside a 0.45 uT step
  EXPECT_TRUE(ambient_flagged({"initial", 3, Vec3(0.0, 0.1, 0.1), 0.45}, 0.3));   // a step's edge within it
  EXPECT_FALSE(ambient_flagged({"initial", 4, Vec3(0.0, 0.27, 0.36), 0.0}, 0.5));
}

TEST(AmbientWatch, TheReasonCountsTheFlaggedPointsAndIsEmptyWithoutThem) {
  const std::vector<AmbientPointRecord> records{{"initial", 0, Vec3(0.01, 0, 0), 0.0},
                                                {"initial", 1, Vec3(0.0, 0.27, 0.36), 0.01},
                                                {"z180", 0, Vec3(0.0, 0.1, 0.0), 0.40}};
  const AmbientSummary s = summarize_ambient(records, 0.3);
  EXPECT_EQ(s.points, 3);
  EXPECT_EQ(s.flagged, 2);
  EXPECT_NEAR(s.largest_change_ut, 0.45, 1e-12);
  EXPECT_DOUBLE_EQ(s.largest_spread_ut, 0.40);
  const std::string reason = ambient_reason(s, 0.3);
  EXPECT_NE(reason.find("ambient field moved beyond ambient.threshold_ut 0.300 uT at 2 of 3 points"), std::string::npos)
      << reason;
  EXPECT_NE(reason.find("0.450 uT"), std::string::npos) << reason;
  EXPECT_EQ(ambient_reason(summarize_ambient({records[0]}, 0.3), 0.3), "");
}

}  // namespace ambient_watch_test
}  // namespace helmcal::sequencer
