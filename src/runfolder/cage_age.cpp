#include "runfolder/cage_age.hpp"

#include <fmt/format.h>

#include <cstdio>
#include <ctime>

#include "common/error.hpp"

namespace helmcal::runfolder {

double age_hours(std::string_view time, std::chrono::system_clock::time_point now) {
  const std::string text(time);
  std::tm tm{};
  double seconds = 0.0;
  char zone = 0;
  const int got = std::sscanf(text.c_str(), "%4d-%2d-%2dT%2d:%2d:%lf%c", &tm.tm_year, &tm.tm_mon, &tm.tm_mday,
                              &tm.tm_hour, &tm.tm_min, &seconds, &zone);
  if (got != 7 || zone != 'Z' || tm.tm_mon < 1 || tm.tm_mon > 12 || tm.tm_mday < 1 || tm.tm_mday > 31 ||
      seconds < 0.0 || seconds >= 61.0) {
    throw InputError(fmt::format("time '{}': expected ISO 8601 UTC like 2026-12-12T15:40:01.123Z", text));
  }
  tm.tm_year -= 1900;
  tm.tm_mon -= 1;
  tm.tm_sec = 0;
  const std::time_t whole_minutes = timegm(&tm);
  const auto then = std::chrono::system_clock::from_time_t(whole_minutes) +
                    std::chrono::duration_cast<std::chrono::system_clock::duration>(std::chrono::duration<double>(seconds));
  return std::chrono::duration<double, std::ratio<3600>>(now - then).count();
}

bool older_than(std::string_view time, double max_age_h, std::chrono::system_clock::time_point now) {
  return age_hours(time, now) > max_age_h;
}

}  // namespace helmcal::runfolder
