#pragma once
// The preview calibration after each sweep: the fit of every point on disk so far (all sweeps of
// measurements.csv), so a bad sweep shows before the next orientation. It is a preview, not the
// campaign's calibration: no combining of orientations, no acceptance; the final calibrate step
// decides. In a campaign of several sensors it fits the primary (the first sensor of the file). Runs on the live server's thread, never on the sequencer's.
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

namespace helmcal::live {

// {"type": "preview", "preview": {"after_sweep", "points", "sensor", "residual_std_ut", "residual_pp_ut",
//  "before_std_ut", "noise_floor_ut", "residuals": [{"sweep", "target_ut", "residual_ut"}, ...]}}
// or, when there is not enough to fit yet, "preview": {"after_sweep", "points", "note"}.
nlohmann::json preview_of(const std::string& measurements_csv, const std::string& after_sweep);

// The EventDeriver the run's server uses: a preview after each "sweep_end" event.
std::optional<nlohmann::json> preview_after_sweep(const nlohmann::json& event);

}  // namespace helmcal::live
