// SGP4 against the published verification ephemerides of Vallado et al. (2006), AIAA 2006-6753
// (tests/data/orbit/sgp4_verification.txt names the cases and where the files come from).
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "orbit/sgp4.hpp"
#include "orbit/tle.hpp"

namespace helmcal::orbit {
namespace {

struct Expected {
  double minutes;
  Eigen::Vector3d r_km, v_km_s;
};
struct Case {
  std::string line1, line2;
  std::vector<Expected> rows;
};

std::vector<Case> verification_cases() {
  std::ifstream in(std::string(HELMCAL_SOURCE_DIR) + "/tests/data/orbit/sgp4_verification.txt");
  std::vector<Case> cases;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (line == "tle") {
      Case c;
      std::getline(in, c.line1);
      std::getline(in, c.line2);
      cases.push_back(c);
      continue;
    }
    std::istringstream row(line);
    Expected e;
    row >> e.minutes >> e.r_km.x() >> e.r_km.y() >> e.r_km.z() >> e.v_km_s.x() >> e.v_km_s.y() >> e.v_km_s.z();
    cases.back().rows.push_back(e);
  }
  return cases;
}

TEST(Sgp4, MatchesTheVerificationEphemeridesWithinOneMetre) {
  const std::vector<Case> cases = verification_cases();
  ASSERT_EQ(cases.size(), 4u);
  std::size_t rows = 0;
  for (const Case& c : cases) {
    const Sgp4 sgp4(parse_tle(c.line1, c.line2, "sgp4_verification.txt"));
    for (const Expected& e : c.rows) {
      const TemeState s = sgp4.propagate(e.minutes);
      EXPECT_LT((s.position_km - e.r_km).norm() * 1000.0, 1.0)
          << "TLE " << sgp4.tle().catalog_number << " at " << e.minutes << " min";
      EXPECT_LT((s.velocity_km_s - e.v_km_s).norm() * 1000.0, 1e-3)  // 1 mm/s
          << "TLE " << sgp4.tle().catalog_number << " at " << e.minutes << " min";
      ++rows;
    }
  }
  EXPECT_EQ(rows, 13u + 25u + 4u + 4u);
}

TEST(Sgp4, RefusesADeepSpaceElementSet) {
  // Molniya 2-14 of SGP4-VER.TLE, 12 h period.
  const Tle molniya = parse_tle("1 08195U 75081A   06176.33215444  .00000099  00000-0  11873-3 0   813",
                                "2 08195  64.1586 279.0717 6877146 264.7651  20.2257  2.00491383225656",
                                "test");
  EXPECT_THROW(Sgp4{molniya}, InputError);
}

TEST(Tle, ReadsTheFieldsByColumn) {
  const Tle t = parse_tle("1 00005U 58002B   00179.78495062  .00000023  00000-0  28098-4 0  4753",
                          "2 00005  34.2682 348.7242 1859667 331.7664  19.3264 10.82419157413667", "test");
  EXPECT_EQ(t.catalog_number, "00005");
  EXPECT_DOUBLE_EQ(t.eccentricity, 0.1859667);
  EXPECT_DOUBLE_EQ(t.bstar_per_earth_radius, 0.28098e-4);
  EXPECT_DOUBLE_EQ(t.mean_motion_rev_per_day, 10.82419157);
  // 2000 day 179.78495062 = 2000-06-27T18:50:19.7336 UTC (JD 2451723.28495062).
  EXPECT_NEAR(t.epoch.julian_date(), 2451723.28495062, 1e-8);
}

TEST(Tle, RefusesABadChecksumWithTheLineAndColumn) {
  try {
    parse_tle("1 00005U 58002B   00179.78495062  .00000023  00000-0  28098-4 0  4754",
              "2 00005  34.2682 348.7242 1859667 331.7664  19.3264 10.82419157413667", "sat.tle");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("sat.tle:1"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("checksum"), std::string::npos) << e.what();
  }
}

TEST(Tle, FindsTheElementSetAfterANameLine) {
  const Tle t = parse_tle_text(
      "VANGUARD 1\n1 00005U 58002B   00179.78495062  .00000023  00000-0  28098-4 0  4753\r\n"
      "2 00005  34.2682 348.7242 1859667 331.7664  19.3264 10.82419157413667\n",
      "test");
  EXPECT_EQ(t.catalog_number, "00005");
  EXPECT_THROW(parse_tle_text("just a name\n", "x.tle"), InputError);
}

}  // namespace
}  // namespace helmcal::orbit
