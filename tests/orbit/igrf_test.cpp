// IGRF-14 against test values computed with IAGA's igrf14syn (tests/data/orbit/
// igrf14_geodetic_test_values.txt names where they come from).
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "common/error.hpp"
#include "orbit/igrf.hpp"

namespace helmcal::orbit {
namespace {

TEST(Igrf, MatchesIgrf14synGeodeticTestValuesWithinOneNanotesla) {
  std::ifstream in(std::string(HELMCAL_SOURCE_DIR) + "/tests/data/orbit/igrf14_geodetic_test_values.txt");
  std::string line;
  int rows = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream row(line);
    double year, alt_km, colat_deg, lon_deg, x, y, z, f;
    row >> year >> alt_km >> colat_deg >> lon_deg >> x >> y >> z >> f;
    ASSERT_TRUE(row) << line;
    const double lon = lon_deg > 180.0 ? lon_deg - 360.0 : lon_deg;
    const Eigen::Vector3d b = Igrf::igrf14().field_ned_nt(year, 90.0 - colat_deg, lon, alt_km);
    EXPECT_NEAR(b.x(), x, 1.0) << line;
    EXPECT_NEAR(b.y(), y, 1.0) << line;
    EXPECT_NEAR(b.z(), z, 1.0) << line;
    EXPECT_NEAR(b.norm(), f, 1.0) << line;
    ++rows;
  }
  EXPECT_EQ(rows, 42);
}

TEST(Igrf, RefusesADateOutsideTheModel) {
  EXPECT_THROW(Igrf::igrf14().field_ned_nt(1899.9, 0, 0, 0), InputError);
  EXPECT_THROW(Igrf::igrf14().field_ned_nt(2035.1, 0, 0, 0), InputError);
  EXPECT_NO_THROW(Igrf::igrf14().field_ned_nt(2035.0, 0, 0, 0));
}

TEST(Igrf, RefusesAMalformedTableWithItsLine) {
  try {
    Igrf::from_shc("# comment\n1 1 2 2 1 2020.0 2025.0\n2020.0 2025.0\n1 0 -29403.41 -29350.0\n1 1 1 2\n",
                   "bad.shc");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.shc:6"), std::string::npos) << e.what();
  }
  EXPECT_THROW(Igrf::from_shc("1 1 2 2 1 2020.0 2025.0\n2020.0 2025.0\n1 1 0 0\n", "bad.shc"), InputError);
}

}  // namespace
}  // namespace helmcal::orbit
