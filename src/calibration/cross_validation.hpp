#pragma once
#include <cstddef>
// 5-fold cross-validation by point, for each method: does the fit predict points it did not see
// as well as the ones it was fitted on?
//
// Folds are deterministic: point i (in the seeded order prepare() leaves) is in fold i mod 5.
// Each fold is refitted on the other four and its points are predicted; the held-out rms pools
// every point's prediction. CV runs on the averaged points, never the raw samples (cheap: five
// fits of a few hundred points).
//
// The overfit rule. With m residuals and p parameters, noise alone gives an in-sample rms of
// sigma sqrt((m - p) / m) and a held-out rms of sigma sqrt(1 + p / m_train), m_train = 4m/5, so
//   expected ratio = sqrt( (1 + p / m_train) * m / (m - p) ).
// Both rms values scatter by ~1/sqrt(2m) relative; their ratio by at most ~1/sqrt(m). A fit is
// flagged when held_out / in_sample > expected * (1 + 3 / sqrt(m)): three standard deviations
// beyond what its statistics allow. Model error that generalises (the ellipsoid on the paper's
// sensor) raises both rms together and is not flagged; a fit that bends to its points is.
#include <string>
#include <vector>

#include "calibration/calibration_options.hpp"
#include "calibration/result.hpp"
#include "calibration/vector_fit.hpp"

namespace helmcal::calibration {

inline constexpr int kCrossValidationFolds = 5;
// Cross-validation uses at most this many points, evenly strided through the seeded order: the
// held-out statistic is settled long before that (its relative spread is ~1/sqrt(m)), and five
// refits on 25 000 point means would cost more than the calibration itself.
inline constexpr std::size_t kCrossValidationMaxPoints = 2000;

// CrossValidation (held-out against in-sample rms) is declared in calibration/result.hpp.


// The rule above, filled in from the two rms values.
CrossValidation judge_cross_validation(double in_sample_rms_ut, double held_out_rms_ut,
                                       int residuals, int parameters);

// Scalar: residual (|g(raw)| - 1) F, p = 12, refitted with the options' solver.
CrossValidation cross_validate_scalar(const std::vector<Vec3>& raw_normalised,
                                      const CalibrationOptions& options);
// The same with the fit on all points already done (calibrate() has it): five refits, not six.
CrossValidation cross_validate_scalar(const std::vector<Vec3>& raw_normalised,
                                      const CalibrationOptions& options, const Constants& fitted);

// Vector: residual |R g(raw) - b| F (3 per point), p = 15 (18 with the residual field).
CrossValidation cross_validate_vector(const std::vector<VectorPoint>& points,
                                      const VectorFitSettings& settings, double field_ut);

// Ellipsoid: residual (|W (raw - o)| - 1) F, p = 9. Folds whose fit is no ellipsoid are skipped
// (their points count as not predicted: folds_used says how many ran).
CrossValidation cross_validate_ellipsoid(const std::vector<Vec3>& raw_normalised, double field_ut);

// The verdict reason for a flagged fit, naming the method, both rms values and the limit.
std::string cross_validation_reason(const std::string& method, const CrossValidation& cv);

}  // namespace helmcal::calibration
