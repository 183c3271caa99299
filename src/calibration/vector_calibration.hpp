#pragma once
// The vector method end to end (the fit itself is calibration/vector_fit.hpp): metrics against
// the applied field, the vector noise floor, and the verdict.
//
// Vector noise floor: the error vector of point i is R J_i n_i (J_i = d g / d raw, n_i the raw
// noise averaged over k_i samples), so with per-axis noise sigma_N and p fitted parameters
//   floor = sigma_N sqrt( mean_i(|J_i|_F^2 / k_i) (3n - p) / (3n) ),
// the rms |error| that noise alone leaves. The fit is rejected when rms > 3 x floor, as the
// scalar fit is for its std.
#include <vector>

#include "calibration/calibration_options.hpp"
#include "calibration/result.hpp"
#include "calibration/sample.hpp"

namespace helmcal::calibration {

// Averaged points with the applied field (fixture frame) on every row. Throws InputError saying
// the bx,by,bz columns are needed when a row lacks them, or when there are fewer than 13 points.
VectorReport calibrate_vector(const std::vector<Sample>& samples, const CalibrationOptions& options);

// A campaign: un-averaged samples in several fixture orientations; fits e jointly (applied
// field in the fixture frame: target + O_i e). Throws InputError for fewer than two orientations.
VectorReport calibrate_vector_campaign(const std::vector<OrientedSample>& samples,
                                       const CalibrationOptions& options);

// The vector error and heading metrics of corrected points (fixture frame, normalised) against
// the applied field, in uT.
VectorMetrics vector_metrics(const std::vector<Vec3>& corrected, const std::vector<Vec3>& applied,
                             double field_ut);

}  // namespace helmcal::calibration
