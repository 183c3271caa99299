#include <gtest/gtest.h>

#include <string>

#include "common/error.hpp"
#include "playback/profile_check.hpp"

namespace helmcal::playback {
namespace {

SupplyEnvelope supply() {
  SupplyEnvelope s;
  s.coil_matrix_ut_per_a = Mat3::Identity() * 40.0;  // 40 uT/A
  s.max_current_a = 2.0;
  s.max_slew_a_per_s = 5.0;
  s.config_path = "lab.yaml";
  return s;
}

Profile ramp(double step_s, double field_step_ut, int rows) {
  Profile p;
  p.source = "p.csv";
  for (int i = 0; i < rows; ++i) p.samples.push_back({i * step_s, Vec3(i * field_step_ut, 0, 0), i + 2});
  return p;
}

std::string error_of(const Profile& p, const SupplyEnvelope& s, const AmbientField& a, const PlaybackTiming& t = {}) {
  try {
    check_profile(p, s, a, t);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ProfileCheck, CurrentsWithTheBoundThenWithTheMeasuredField) {
  // 40 uT/A and 2 A: 80 uT in all. With |E| <= 65 uT only 15 uT remain for the profile.
  const Profile p = ramp(1.0, 5.0, 5);  // 0..20 uT on x
  const std::string e = error_of(p, supply(), AmbientField{});
  EXPECT_NE(e.find("p.csv:6: t_s = 4 s"), std::string::npos) << e;  // 20 uT: 2.125 A
  EXPECT_NE(e.find("2.1250 A on axis x"), std::string::npos) << e;
  EXPECT_NE(e.find("allows 2 A (supply.limits.max_current_a in lab.yaml)"), std::string::npos) << e;
  EXPECT_NE(e.find("raise supply.limits.max_current_a"), std::string::npos) << e;
  // Measured E = (-30, 0, 0) uT: I_x = (b + 30) / 40, 20 uT needs 1.25 A.
  const ProfileNeeds needs = check_profile(p, supply(), {.earth_field_ut = Vec3(-30, 0, 0)}, {});
  EXPECT_NEAR(needs.max_current_a.x(), 1.25, 1e-12);
  EXPECT_NEAR(needs.max_current_a.y(), 0.0, 1e-12);
  EXPECT_NE(error_of(p, supply(), {.earth_field_ut = Vec3(-90, 0, 0)}).find("p.csv:2: t_s = 0 s"), std::string::npos);
}

TEST(ProfileCheck, SlewIsTheCurrentStepOverTheWallClockInterval) {
  const Profile p = ramp(0.1, 2.0, 4);  // 2 uT per 0.1 s = 0.05 A per 0.1 s = 0.5 A/s
  const ProfileNeeds needs = check_profile(p, supply(), {.earth_field_ut = Vec3::Zero()}, {});
  EXPECT_NEAR(needs.max_slew_a_per_s.x(), 0.5, 1e-9);
  EXPECT_NEAR(needs.max_update_rate_hz, 10.0, 1e-9);
  // At 20x the same profile needs 10 A/s.
  const std::string e = error_of(p, supply(), {.earth_field_ut = Vec3::Zero()}, {.speed = 20.0});
  EXPECT_NE(e.find("p.csv:3: t_s = 0.1 s: axis x must change by 0.0500 A"), std::string::npos) << e;
  EXPECT_NE(e.find("10.000 A/s"), std::string::npos) << e;
  EXPECT_NE(e.find("--speed below 10"), std::string::npos) << e;
}

TEST(ProfileCheck, TheFixtureOrientationTurnsTheField) {
  const Profile p = ramp(1.0, 5.0, 3);
  PlaybackTiming turned;
  turned.fixture_to_coil << 0, -1, 0, 1, 0, 0, 0, 0, 1;  // 90 deg about z: fixture x -> coil y
  const ProfileNeeds needs = check_profile(p, supply(), {.earth_field_ut = Vec3::Zero()}, turned);
  EXPECT_NEAR(needs.max_current_a.x(), 0.0, 1e-12);
  EXPECT_NEAR(needs.max_current_a.y(), 0.25, 1e-12);
}

}  // namespace
}  // namespace helmcal::playback
