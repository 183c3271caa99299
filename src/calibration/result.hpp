#pragma once
// What a calibration produces: one result type for every solver, plus metrics and verdict.
#include <optional>
#include <string>
#include <vector>

#include "calibration/constants.hpp"
#include "calibration/coverage.hpp"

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
  // Where the solver started (calibration/closed_form_start.hpp): the closed-form constants, the
  // hard-iron centre they imply (raw, normalised) and which closed form gave them.
  Constants start;
  Vec3 start_centre = Vec3::Zero();
  std::string start_method;
};

// 5-fold cross-validation of one method: calibration/cross_validation.hpp has the rule.
// Held-out against in-sample residual of one method (uT), and the verdict of the rule above.
struct CrossValidation {
  double in_sample_rms_ut = 0.0;
  double held_out_rms_ut = 0.0;
  double ratio = 0.0;           // held_out / in_sample
  double expected_ratio = 0.0;  // what noise alone gives
  double limit_ratio = 0.0;     // expected * (1 + 3 / sqrt(m))
  int residuals = 0;            // m
  int parameters = 0;           // p
  int folds_used = 0;
  bool overfit = false;         // ratio > limit_ratio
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

// The vector fit's errors against the applied field, fixture frame: |R g(raw) - b| (uT) and the
// heading error of R g(raw) against b (calibration/heading.hpp).
struct VectorMetrics {
  double rms_ut = 0.0;
  double max_ut = 0.0;
  double heading_rms_deg = 0.0;
  double heading_max_deg = 0.0;
};

// The vector calibration (calibration/vector_calibration.hpp): b_fixture = R . g(raw).
struct VectorReport {
  FitResult fit;                                     // the 12 constants with sigma
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // sensor -> fixture
  Vec3 rotation_axis = Vec3::Zero();                 // unit axis; zero when there is no rotation
  double rotation_angle_deg = 0.0;
  Vec3 rotation_sigma_deg = Vec3::Zero();            // about the fixture's x, y, z
  // Covariance of the small rotation error about the fixture's x, y, z (rad^2); its diagonal's
  // root is rotation_sigma_deg in radians. Relative alignment of sensors needs the off-diagonals.
  Eigen::Matrix3d rotation_covariance_rad2 = Eigen::Matrix3d::Zero();
  std::optional<Vec3> residual_field_ut;             // campaigns: e, coil frame
  std::optional<Vec3> residual_field_sigma_ut;
  VectorMetrics metrics;
  double noise_floor_ut = 0.0;                       // the rms |error| that noise alone leaves
  Verdict verdict;
  std::optional<CrossValidation> cross_validation;  // on the points (calibration/cross_validation.hpp)
};

// The algebraic ellipsoid fit of Li & Griffiths (2004), for comparison only:
// corrected = W (raw - offset), W symmetric, scaled so the corrected magnitude is the field.
struct EllipsoidMetrics {
  double std_ut = 0.0;   // of |corrected| - F
  double pp_ut = 0.0;
  double rms_ut = 0.0;   // |corrected - applied|, when the applied field is known (else NaN)
  double heading_max_deg = 0.0;  // NaN without the applied field
};

struct EllipsoidReport {
  Vec3 offset_ut = Vec3::Zero();
  Eigen::Matrix3d matrix = Eigen::Matrix3d::Identity();
  EllipsoidMetrics metrics;
  std::optional<CrossValidation> cross_validation;
};

// The place and date --field-igrf took the field magnitude from (IGRF-14's main field there).
struct FieldPlace {
  double latitude_deg = 0.0;   // geodetic, WGS-84
  double longitude_deg = 0.0;
  double altitude_km = 0.0;    // above the WGS-84 ellipsoid
  std::string date;            // as the operator wrote it (YYYY-MM-DD, a UTC time or a decimal year)
  double decimal_year = 0.0;   // the date IGRF-14 was evaluated at
};

struct CalibrationReport {
  double field_ut = 0.0;
  // Where field_ut came from: "option" (helmcal calibrate --field-ut), "igrf" (--field-igrf, the
  // place in field_place) or "campaign" (the procedure's sweep field, the sequencer's calibrate
  // step, which sets nothing: hence the default). Empty when read from a calibration.json written
  // before the key existed: unknown, not guessed.
  std::string field_source = "campaign";
  std::optional<FieldPlace> field_place;  // when field_source is "igrf"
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
  std::string noise_source;        // 'repeats' (scatter within points), 'stream', 'option' or 'datasheet'
  std::optional<HeadingStats> heading_before;
  std::optional<HeadingStats> heading_offsets_only;
  std::optional<HeadingStats> heading_after;
  Verdict verdict;
  Coverage coverage;                         // of the point directions (calibration/coverage.hpp)
  std::optional<CrossValidation> cross_validation;  // of the scalar fit, on the points
  std::optional<VectorReport> vector;        // when the vector method ran
  std::optional<EllipsoidReport> ellipsoid;  // when the ellipsoid method ran
};

}  // namespace helmcal::calibration
