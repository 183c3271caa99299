#pragma once
// A run folder's wall time ("2026-12-25T00:40:12.345Z", sequencer/time_text.hpp) back as a
// system_clock time point, for tests that set a recorded row against the simulator's own clock.
#include <chrono>
#include <cstdio>
#include <ctime>
#include <string>

namespace helmcal::test_support {

inline std::chrono::system_clock::time_point parse_iso_ms(const std::string& text) {
  std::tm tm{};
  int ms = 0;
  std::sscanf(text.c_str(), "%d-%d-%dT%d:%d:%d.%dZ", &tm.tm_year, &tm.tm_mon, &tm.tm_mday, &tm.tm_hour, &tm.tm_min,
              &tm.tm_sec, &ms);
  tm.tm_year -= 1900;
  tm.tm_mon -= 1;
  return std::chrono::system_clock::from_time_t(timegm(&tm)) + std::chrono::milliseconds(ms);
}

}  // namespace helmcal::test_support
