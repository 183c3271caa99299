#pragma once
// What a calibration produces: one result type for every solver, plus metrics and verdict.
#include <optional>
#include <string>
#include <vector>

#include "calibration/constants.hpp"

namespace helmcal::calibration {

// Normalised error delta = T - 1 of a data set (paper eq. 3.1), and the same in uT.
struct ErrorStats {
  double delta_min = 0.0;
  double delta_max = 0.0;
  double pp_ut = 0.0;    // (delta_max - delta_min) * field_ut
  double std_ut = 0.0;   // std(delta) * field_ut
  double mean_ut = 0.0;  // mean(delta) * field_ut
};

// One row of the learning history the paper's Fig. 2 plots (one per SGD epoch or LM iteration).
struct HistoryEntry {
  int iteration = 0;
  double delta_min = 0.0;
  double delta_max = 0.0;
  double delta_std = 0.0;
  double loss = 0.0;     // mean of (T - 1)^2 / 2
};

struct FitResult {
  std::string solver;          // "lm" or "sgd"
  int iterations = 0;          // LM iterations or SGD epochs
  bool converged = false;
  std::string stop_reason;     // why the solver stopped, for the operator
  Constants constants;
  Constants sigma;             // 1-sigma of each constant, same shape
  ParameterMatrix covariance = ParameterMatrix::Zero();
  ParameterMatrix correlation = ParameterMatrix::Zero();
  double residual_sigma = 0.0; // sqrt(SSR / (n - p)), normalised
  std::vector<HistoryEntry> history;
};

// Heading error: defined and documented in calibration/heading.hpp.
struct HeadingStats {
  double max_deg = 0.0;
  double rms_deg = 0.0;
};

struct Verdict {
  bool accepted = false;
  std::vector<std::string> reasons;  // empty when accepted
};

struct CalibrationReport {
  double field_ut = 0.0;
  int samples_used = 0;        // rows after rejection
  int points = 0;              // after averaging repeated samples of a point
  int rejected_non_finite = 0;
  int rejected_overflow = 0;
  FitResult fit;
  ErrorStats before;
  ErrorStats after;
  double noise_floor_ut = 0.0;
  double residual_to_floor = 0.0;  // after.std_ut / noise_floor_ut
  double noise_sigma_ut = 0.0;     // per-axis sensor noise of one sample used for the floor
  std::string noise_source;        // 'repeats' (scatter within points), 'option' or 'datasheet'
  std::optional<HeadingStats> heading_before;
  std::optional<HeadingStats> heading_offsets_only;
  std::optional<HeadingStats> heading_after;
  Verdict verdict;
};

}  // namespace helmcal::calibration
