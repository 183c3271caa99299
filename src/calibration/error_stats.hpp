#pragma once
// The paper's normalised error delta = T - 1 (eq. 3.1), summarised.
#include <vector>

#include "calibration/result.hpp"

namespace helmcal::calibration {

// Population statistics (divide by n) of deltas; pp and std scaled to uT by field_ut.
ErrorStats error_stats(const std::vector<double>& deltas, double field_ut);

// delta_i = |v_i| - 1 for normalised vectors.
std::vector<double> magnitude_deltas(const std::vector<Vec3>& normalised);

}  // namespace helmcal::calibration
