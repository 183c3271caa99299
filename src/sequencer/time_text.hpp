#pragma once
// Wall-clock times as the run folder writes them: ISO-8601 UTC, and the folder-name stamp.
#include <chrono>
#include <string>

#include "common/clock.hpp"

namespace helmcal::sequencer {

// "2026-12-12T15:40:01.123Z"
std::string iso_utc(std::chrono::system_clock::time_point t);
inline std::string iso_utc_now(Clock& clock = real_clock()) { return iso_utc(clock.wall_now()); }
// "20261212-154001", for runs/<stamp>-<name>/
std::string folder_stamp(std::chrono::system_clock::time_point t);

}  // namespace helmcal::sequencer
