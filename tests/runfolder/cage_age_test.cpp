// The age rule of `helmcal play --cage`: older than max_age_h warns.
#include <gtest/gtest.h>

#include <chrono>

#include "common/error.hpp"
#include "runfolder/cage_age.hpp"

namespace helmcal::runfolder {
namespace {

using namespace std::chrono;

// 2026-12-12T15:40:01Z as seconds since the epoch (date -u -d 2026-12-12T15:40:01Z +%s).
const system_clock::time_point kMeasured = system_clock::from_time_t(1797090001);

TEST(CageAge, HoursFromTheFileTime) {
  EXPECT_NEAR(age_hours("2026-12-12T15:40:01.000Z", kMeasured), 0.0, 1e-9);
  EXPECT_NEAR(age_hours("2026-12-12T15:40:01.500Z", kMeasured + seconds(1)), 0.5 / 3600.0, 1e-9);
  EXPECT_NEAR(age_hours("2026-12-12T15:40:01Z", kMeasured + hours(9)), 9.0, 1e-9);
  EXPECT_NEAR(age_hours("2026-12-12T15:40:01Z", kMeasured - hours(2)), -2.0, 1e-9);
}

TEST(CageAge, OlderThanMaxAgeOnlyPastIt) {
  EXPECT_FALSE(older_than("2026-12-12T15:40:01Z", 8.0, kMeasured + hours(8)));
  EXPECT_TRUE(older_than("2026-12-12T15:40:01Z", 8.0, kMeasured + hours(8) + seconds(1)));
  EXPECT_FALSE(older_than("2026-12-12T15:40:01Z", 8.0, kMeasured + hours(1)));
  EXPECT_TRUE(older_than("2026-12-12T15:40:01Z", 0.5, kMeasured + hours(1)));
}

TEST(CageAge, UnreadableTimeIsBadInput) {
  EXPECT_THROW(age_hours("yesterday", kMeasured), InputError);
  EXPECT_THROW(age_hours("2026-12-12 15:40:01", kMeasured), InputError);
  EXPECT_THROW(age_hours("2026-13-12T15:40:01Z", kMeasured), InputError);
}

}  // namespace
}  // namespace helmcal::runfolder
