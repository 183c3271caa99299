#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "common/error.hpp"
#include "orbit/earth_frames.hpp"
#include "orbit/kepler.hpp"
#include "orbit/orbit_profile.hpp"
#include "orbit/utc_time.hpp"

namespace helmcal::orbit {
namespace {

TEST(UtcTime, ParsesAndPrintsIsoToTheMillisecond) {
  const UtcTime t = parse_iso_utc("2026-12-16T10:00:00.250Z", "--start");
  EXPECT_EQ(format_iso_utc(t), "2026-12-16T10:00:00.250Z");
  EXPECT_EQ(format_iso_utc(t.plus_seconds(86400.0 * 20 - 0.25)), "2027-01-05T10:00:00.000Z");
  // J2000.0 is JD 2451545.0 = 2000-01-01T12:00Z.
  EXPECT_DOUBLE_EQ(parse_iso_utc("2000-01-01 12:00:00", "x").julian_date(), 2451545.0);
  EXPECT_NEAR(decimal_year(parse_iso_utc("2025-07-02T12:00:00Z", "x")), 2025.5, 1e-9);
  for (const char* bad : {"2026-13-01T00:00:00Z", "2026-02-29T00:00:00Z", "2026-12-16", "yesterday",
                          "2026-12-16T10:00:00.Z", "2026-12-16T10:00:00+01:00"}) {
    EXPECT_THROW(parse_iso_utc(bad, "--start"), InputError) << bad;
  }
}

TEST(UtcTime, GmstAtJ2000) {
  // GMST at 2000-01-01T12:00 UT1 is 280.46061837 deg (Vallado, eq. 3-45's constant term).
  EXPECT_NEAR(gmst_rad(parse_iso_utc("2000-01-01T12:00:00Z", "x")) * 180.0 / M_PI, 280.46061837, 1e-6);
}

TEST(EarthFrames, GeodeticRoundTripsAndTheAxesAreNorthEastDown) {
  const Geodetic g{48.2, 16.37, 520.0};
  const Geodetic back = ecef_to_geodetic(geodetic_to_ecef(g));
  EXPECT_NEAR(back.latitude_deg, g.latitude_deg, 1e-9);
  EXPECT_NEAR(back.longitude_deg, g.longitude_deg, 1e-9);
  EXPECT_NEAR(back.altitude_km, g.altitude_km, 1e-6);
  const Eigen::Matrix3d ned = ned_axes_in_ecef(g);
  EXPECT_TRUE((ned.transpose() * ned).isIdentity(1e-12));
  EXPECT_NEAR(ned.determinant(), 1.0, 1e-12);
  EXPECT_GT(ned.col(0).z(), 0.0);                               // north points up the axis
  EXPECT_LT(ned.col(2).dot(geodetic_to_ecef(g).normalized()), -0.99);  // down points in
  const Eigen::Vector3d r(7000, -1200, 300);
  EXPECT_TRUE(ecef_to_teme(teme_to_ecef(r, 1.234), 1.234).isApprox(r, 1e-14));
}

KeplerOrbit circular_leo() {
  return KeplerOrbit({.semi_major_axis_km = 6878.137, .eccentricity = 0.0, .inclination_deg = 97.4,
                      .raan_deg = 10.0, .arg_perigee_deg = 0.0, .mean_anomaly_deg = 0.0,
                      .epoch = parse_iso_utc("2026-06-01T00:00:00Z", "x")});
}

TEST(OrbitProfile, LvlhAxesFollowTheVelocityAndNadir) {
  const TemeState s = circular_leo().propagate_seconds(1234.0);
  const Eigen::Matrix3d body = body_from_teme(Attitude::lvlh, s);
  EXPECT_TRUE((body * body.transpose()).isIdentity(1e-12));
  EXPECT_NEAR(body.determinant(), 1.0, 1e-12);
  EXPECT_NEAR(body.row(0).dot(s.velocity_km_s.normalized()), 1.0, 1e-9);   // x: velocity
  EXPECT_NEAR(body.row(2).dot(-s.position_km.normalized()), 1.0, 1e-12);  // z: nadir
  EXPECT_TRUE(body_from_teme(Attitude::inertial, s).isIdentity());
  EXPECT_THROW(parse_attitude("nadir"), InputError);
}

TEST(OrbitProfile, RowsOnTheStepsWithTheFieldInEachFrame) {
  const KeplerOrbit orbit = circular_leo();
  const auto state_at = [&](const UtcTime& t) {
    return orbit.propagate_seconds(days_between(orbit.elements().epoch, t) * 86400.0);
  };
  ProfileRequest request{.start = orbit.elements().epoch, .duration_s = 600.0, .step_s = 1.0,
                         .attitude = Attitude::lvlh, .scale = 1.0};
  const std::vector<ProfileRow> rows = orbit_profile(state_at, request);
  ASSERT_EQ(rows.size(), 601u);
  EXPECT_DOUBLE_EQ(rows.back().t_s, 600.0);
  for (const ProfileRow& r : rows) {
    EXPECT_NEAR(r.where.altitude_km, 500.0, 25.0);  // circular at 500 km over an ellipsoid
    EXPECT_NEAR(r.b_body_ut.norm(), r.b_ned_ut.norm(), 1e-9);  // a rotation keeps the magnitude
    EXPECT_GT(r.b_ned_ut.norm(), 15.0);  // LEO: 18-50 uT
    EXPECT_LT(r.b_ned_ut.norm(), 55.0);
  }
  request.scale = 0.5;
  request.attitude = Attitude::inertial;
  const std::vector<ProfileRow> half = orbit_profile(state_at, request);
  EXPECT_NEAR(half[10].b_body_ut.norm(), 0.5 * rows[10].b_ned_ut.norm(), 1e-9);
  EXPECT_TRUE(half[10].b_ned_ut.isApprox(rows[10].b_ned_ut));
  request.step_s = 0.0;
  EXPECT_THROW(orbit_profile(state_at, request), InputError);
  request.step_s = 1.0;
  request.start = parse_iso_utc("2036-01-01T00:00:00Z", "x");
  EXPECT_THROW(orbit_profile(state_at, request), InputError);
}

TEST(KeplerOrbit, RefusesAPerigeeInsideTheEarth) {
  EXPECT_THROW(KeplerOrbit({.semi_major_axis_km = 6000.0, .epoch = {}}), InputError);
  EXPECT_THROW(KeplerOrbit({.semi_major_axis_km = 7000.0, .eccentricity = 1.2, .epoch = {}}), InputError);
}

}  // namespace
}  // namespace helmcal::orbit
