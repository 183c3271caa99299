#include "calibration/cross_validation.hpp"

#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "calibration/ellipsoid.hpp"
#include "calibration/inverse_model.hpp"
#include "calibration/solvers.hpp"

namespace helmcal::calibration {

namespace {

bool in_fold(std::size_t i, int fold) { return static_cast<int>(i % kCrossValidationFolds) == fold; }

template <typename T>
std::vector<T> training_set(const std::vector<T>& all, int fold) {
  std::vector<T> out;
  out.reserve(all.size());
  for (std::size_t i = 0; i < all.size(); ++i)
    if (!in_fold(i, fold)) out.push_back(all[i]);
  return out;
}

// Every k-th point, so that at most kCrossValidationMaxPoints remain (the order is already the
// seeded shuffle of prepare(), so a stride is a fair sample).
template <typename T>
std::vector<T> capped(const std::vector<T>& all) {
  if (all.size() <= kCrossValidationMaxPoints) return all;
  const std::size_t stride = (all.size() + kCrossValidationMaxPoints - 1) / kCrossValidationMaxPoints;
  std::vector<T> out;
  out.reserve(all.size() / stride + 1);
  for (std::size_t i = 0; i < all.size(); i += stride) out.push_back(all[i]);
  return out;
}

double rms(double sum_squares, std::size_t count) {
  return count == 0 ? std::numeric_limits<double>::quiet_NaN()
                    : std::sqrt(sum_squares / static_cast<double>(count));
}

double magnitude_error_sq(const Vec3& corrected) {
  const double d = corrected.norm() - 1.0;
  return d * d;
}

}  // namespace

CrossValidation judge_cross_validation(double in_sample_rms_ut, double held_out_rms_ut,
                                       int residuals, int parameters) {
  CrossValidation cv;
  cv.in_sample_rms_ut = in_sample_rms_ut;
  cv.held_out_rms_ut = held_out_rms_ut;
  cv.residuals = residuals;
  cv.parameters = parameters;
  const double m = residuals, p = parameters;
  const double m_train = m * (kCrossValidationFolds - 1) / kCrossValidationFolds;
  cv.expected_ratio = m > p ? std::sqrt((1.0 + p / m_train) * m / (m - p))
                            : std::numeric_limits<double>::infinity();
  cv.limit_ratio = cv.expected_ratio * (1.0 + 3.0 / std::sqrt(m));
  cv.ratio = in_sample_rms_ut > 0.0 ? held_out_rms_ut / in_sample_rms_ut
                                    : std::numeric_limits<double>::infinity();
  // A perfect in-sample fit (no noise at all) with a perfect prediction is no overfit.
  if (in_sample_rms_ut == 0.0 && held_out_rms_ut == 0.0) cv.ratio = 1.0;
  cv.overfit = !(cv.ratio <= cv.limit_ratio);
  return cv;
}

CrossValidation cross_validate_scalar(const std::vector<Vec3>& raw, const CalibrationOptions& options) {
  const FitResult all = options.solver == "sgd" ? solve_sgd(raw, options) : solve_lm(raw, options);
  return cross_validate_scalar(raw, options, all.constants);
}

CrossValidation cross_validate_scalar(const std::vector<Vec3>& all_raw, const CalibrationOptions& options,
                                      const Constants& all_fitted) {
  // Over the cap the in-sample fit is redone on the subset, so that both sides of the ratio
  // come from the same m points (the rule's expected inflation assumes so).
  const std::vector<Vec3> raw = capped(all_raw);
  const Constants fitted = raw.size() == all_raw.size() ? all_fitted
                           : (options.solver == "sgd" ? solve_sgd(raw, options) : solve_lm(raw, options)).constants;
  double in_sq = 0.0;
  for (const Vec3& x : raw) in_sq += magnitude_error_sq(correct(fitted, x));
  double out_sq = 0.0;
  std::size_t predicted = 0;
  for (int fold = 0; fold < kCrossValidationFolds; ++fold) {
    const std::vector<Vec3> train = training_set(raw, fold);
    const FitResult f = options.solver == "sgd" ? solve_sgd(train, options) : solve_lm(train, options);
    for (std::size_t i = 0; i < raw.size(); ++i)
      if (in_fold(i, fold)) {
        out_sq += magnitude_error_sq(correct(f.constants, raw[i]));
        ++predicted;
      }
  }
  CrossValidation cv = judge_cross_validation(rms(in_sq, raw.size()) * options.field_ut,
                                              rms(out_sq, predicted) * options.field_ut,
                                              static_cast<int>(raw.size()), kParameterCount);
  cv.folds_used = kCrossValidationFolds;
  return cv;
}

CrossValidation cross_validate_vector(const std::vector<VectorPoint>& all_points,
                                      const VectorFitSettings& settings, double field_ut) {
  const std::vector<VectorPoint> points = capped(all_points);
  const auto error_sq = [](const VectorFit& f, const VectorPoint& p) {
    const Vec3 predicted = apply_vector(f.fit.constants, f.rotation, p.raw);
    const Vec3 target = p.applied + (f.residual_field ? Vec3(p.orientation * *f.residual_field)
                                                      : Vec3::Zero());
    return (predicted - target).squaredNorm();
  };
  const VectorFit all = fit_vector(points, settings);
  double in_sq = 0.0;
  for (const VectorPoint& p : points) in_sq += error_sq(all, p);
  double out_sq = 0.0;
  std::size_t predicted = 0;
  for (int fold = 0; fold < kCrossValidationFolds; ++fold) {
    const VectorFit f = fit_vector(training_set(points, fold), settings);
    for (std::size_t i = 0; i < points.size(); ++i)
      if (in_fold(i, fold)) {
        out_sq += error_sq(f, points[i]);
        ++predicted;
      }
  }
  const int parameters = kParameterCount + 3 + (settings.fit_residual_field ? 3 : 0);
  CrossValidation cv = judge_cross_validation(rms(in_sq, points.size()) * field_ut,
                                              rms(out_sq, predicted) * field_ut,
                                              3 * static_cast<int>(points.size()), parameters);
  cv.folds_used = kCrossValidationFolds;
  return cv;
}

CrossValidation cross_validate_ellipsoid(const std::vector<Vec3>& all_raw, double field_ut) {
  const std::vector<Vec3> raw = capped(all_raw);
  const EllipsoidFit all = fit_ellipsoid(raw);
  double in_sq = 0.0;
  for (const Vec3& x : raw) in_sq += magnitude_error_sq(apply_ellipsoid(all, x));
  double out_sq = 0.0;
  std::size_t predicted = 0;
  int folds_used = 0;
  for (int fold = 0; fold < kCrossValidationFolds; ++fold) {
    const EllipsoidFit f = fit_ellipsoid(training_set(raw, fold));
    if (!f.ok) continue;
    ++folds_used;
    for (std::size_t i = 0; i < raw.size(); ++i)
      if (in_fold(i, fold)) {
        out_sq += magnitude_error_sq(apply_ellipsoid(f, raw[i]));
        ++predicted;
      }
  }
  CrossValidation cv = judge_cross_validation(rms(in_sq, raw.size()) * field_ut,
                                              rms(out_sq, predicted) * field_ut,
                                              static_cast<int>(raw.size()), 9);
  cv.folds_used = folds_used;
  return cv;
}

std::string cross_validation_reason(const std::string& method, const CrossValidation& cv) {
  return fmt::format(
      "the {} fit predicts held-out points worse than noise allows: held-out rms {:.3f} uT, "
      "in-sample {:.3f} uT, ratio {:.2f} above the limit {:.2f}; the fit bends to its points: "
      "measure more field directions over the sphere",
      method, cv.held_out_rms_ut, cv.in_sample_rms_ut, cv.ratio, cv.limit_ratio);
}

}  // namespace helmcal::calibration
