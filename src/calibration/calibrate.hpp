#pragma once
// The whole scalar calibration of one data set: preprocessing, the chosen solver, uncertainty,
// metrics before and after, the noise floor, heading error (when the applied field is known)
// and the verdict.
#include <vector>

#include "calibration/calibration_options.hpp"
#include "calibration/result.hpp"
#include "calibration/sample.hpp"

namespace helmcal::calibration {

// Throws InputError (without a file name: the caller adds it) for bad options, no usable rows,
// or fewer than 13 distinct points (12 constants plus one degree of freedom for the noise).
// A fit that is computed but fails acceptance is returned with verdict.accepted = false.
CalibrationReport calibrate(const std::vector<Sample>& samples, const CalibrationOptions& options);

// The least number of distinct points calibrate() accepts.
inline constexpr int kMinimumPoints = kParameterCount + 1;

}  // namespace helmcal::calibration
