#pragma once
// The per-axis noise of a stream (a free rotation recorded row by row, no repeats), from the data.
//
// For white noise of std sigma the second difference d_i = x[i-1] - 2 x[i] + x[i+1] has std
// sqrt(1 + 4 + 1) sigma = sqrt(6) sigma, while a slow rotation contributes only about
// F theta^2 (theta the turn per row, radians): 20 000 rows over the sphere turn ~0.006 rad a row,
// 2e-3 uT at 60 uT. The scale is robust, 1.4826 MAD / sqrt(6), so the odd jump (a fast turn, a
// glitch) does not inflate it.
//
// A sweep of separate points is not a stream: consecutive rows are different field directions and
// their second differences measure the sweep, not the noise. So the rows count as a stream only
// when the median step between consecutive readings is below kStreamMaxStep of the field
// (3 deg), and there are at least kStreamMinRows of them.
#include <optional>
#include <vector>

#include "calibration/constants.hpp"

namespace helmcal::calibration {

inline constexpr double kStreamMaxStep = 0.05;      // of the field, median over the rows
inline constexpr std::size_t kStreamMinRows = 100;

// readings in uT in recorded order; field_ut the field magnitude. Empty when the rows are not a
// stream by the rule above.
std::optional<Vec3> stream_noise_ut(const std::vector<Vec3>& readings_ut, double field_ut);

}  // namespace helmcal::calibration
