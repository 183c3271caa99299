#pragma once
// How old a cage.json is, and the rule `helmcal play --cage` applies to it: the Earth field in a
// lab drifts (cars, lifts, the building's steel) and K with temperature, so an estimate more than
// max_age_h old is used with a warning (docs/playback.md), not refused.
#include <chrono>
#include <string>
#include <string_view>

namespace helmcal::runfolder {

// Hours from `time` (ISO 8601 UTC as the run folder writes it, "2026-12-12T15:40:01.123Z") to
// now; negative for a time in the future. Throws InputError for a time it cannot read.
double age_hours(std::string_view time, std::chrono::system_clock::time_point now);

// True when a file measured at `time` is older than max_age_h at `now`.
bool older_than(std::string_view time, double max_age_h, std::chrono::system_clock::time_point now);

}  // namespace helmcal::runfolder
