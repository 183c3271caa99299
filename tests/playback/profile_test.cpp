#include <gtest/gtest.h>

#include <string>

#include "common/error.hpp"
#include "orbit/kepler.hpp"
#include "orbit/orbit_csv.hpp"
#include "orbit/orbit_profile.hpp"
#include "playback/profile.hpp"

namespace helmcal::playback {
namespace {

std::string error_of(const std::string& text) {
  try {
    parse_profile_csv(text, "p.csv");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ProfileCsv, ReadsTheColumnsByNameBesideOthers) {
  const Profile p = parse_profile_csv(
      "# a comment\nnote,bz_ut,t_s,by_ut,bx_ut\nfirst,3,0,2,1\n# between\nsecond,-3,0.5,-2,-1\n", "p.csv");
  ASSERT_EQ(p.samples.size(), 2u);
  EXPECT_EQ(p.samples[1].field_ut, Vec3(-1, -2, -3));
  EXPECT_DOUBLE_EQ(p.samples[1].t_s, 0.5);
  EXPECT_EQ(p.where(1), "p.csv:5");
  EXPECT_DOUBLE_EQ(p.duration_s(), 0.5);
}

TEST(ProfileCsv, RefusesBadRowsWithFileAndLine) {
  EXPECT_NE(error_of("t_s,bx_ut,by_ut\n0,1,2\n").find("missing column 'bz_ut'"), std::string::npos);
  EXPECT_NE(error_of("t_s,bx_ut,by_ut,bz_ut\n0,1,2,3\n1,1,x,3\n").find("p.csv:3"), std::string::npos);
  EXPECT_NE(error_of("t_s,bx_ut,by_ut,bz_ut\n0,1,2,3\n1,1,2,3\n1,1,2,3\n").find("p.csv:4: t_s = 1 s does not increase"),
            std::string::npos);
  EXPECT_NE(error_of("t_s,bx_ut,by_ut,bz_ut\n0.5,1,2,3\n").find("p.csv:2: the first t_s"), std::string::npos);
  EXPECT_NE(error_of("t_s,bx_ut,by_ut,bz_ut\n0,1,nan,3\n").find("p.csv:2: a time or field is not finite"),
            std::string::npos);
  EXPECT_NE(error_of("t_s,bx_ut,by_ut,bz_ut\n").find("no rows"), std::string::npos);
  EXPECT_NE(error_of("t_s,bx_ut,by_ut,bz_ut\n0,1,2\n").find("p.csv:2"), std::string::npos);
}

TEST(ProfileCsv, HelmcalOrbitOutputPlaysAsItIs) {
  const orbit::KeplerOrbit kepler({.semi_major_axis_km = 6878.137, .eccentricity = 0.001, .inclination_deg = 51.6,
                                   .raan_deg = 0, .arg_perigee_deg = 0, .mean_anomaly_deg = 0,
                                   .epoch = orbit::parse_iso_utc("2026-03-01T00:00:00Z", "x")});
  const auto rows = orbit::orbit_profile(
      [&](const orbit::UtcTime& t) {
        return kepler.propagate_seconds(orbit::days_between(kepler.elements().epoch, t) * 86400.0);
      },
      {.start = kepler.elements().epoch, .duration_s = 20, .step_s = 2, .attitude = orbit::Attitude::lvlh, .scale = 1});
  const Profile p = parse_profile_csv(orbit::format_orbit_csv(rows, {"made by the test"}), "orbit.csv");
  ASSERT_EQ(p.samples.size(), rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_DOUBLE_EQ(p.samples[i].t_s, rows[i].t_s);
    EXPECT_LT((p.samples[i].field_ut - rows[i].b_body_ut).norm(), 1e-5);  // printed to 10 pT
  }
}

}  // namespace
}  // namespace helmcal::playback
