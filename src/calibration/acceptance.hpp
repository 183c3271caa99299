#pragma once
// Whether a fit may be used, with the reasons when not (after ArduPilot's CompassCalibrator:
// explicit physical bounds, one reason per violated bound). The bounds and why:
//   B in [0.5, 2]   the HMC5883L gain is specified to a few %; a scale off by 2x means a wrong
//                   gain setting or --field-ut, or a degenerate fit.
//   |C| <= 0.05     the datasheet's linearity is 0.1 % of full scale; a 5 % cubic term at the
//                   field magnitude means saturation or a fit absorbing something else
//                   (Table I: 0.008 at most).
//   |O| <= 0.2      0.2 is 11 deg of axis misalignment, beyond any fixture and sensor die
//                   (Table I: 0.099, 5.7 deg).
//   residual/floor <= 3   a calibrated std three times what noise explains is unmodelled
//                   error: a drifting field, outliers, wrong coil constants.
//   |A| <= 10       an offset ten times the field: the sensor spends most of its range on its own
//                   offset, or --field-ut is wrong. (It was 1 while the fit started at the
//                   identity, which collapses near that offset; the closed-form start fits
//                   offsets of several fields, tested up to 3.)
//   spread >= 0.25  the corrected points must span the sphere: if the smallest principal std of
//                   the corrected cloud (1/sqrt(3) = 0.58 for a full sphere) is below 0.25, the
//                   scale constants have shrunk the data to a patch where |T| = 1 is trivially
//                   met, or the data never covered the sphere.
// Also rejected: non-finite constants or sigma, and a solver that did not converge.
#include <optional>
#include <string>
#include <vector>

#include "calibration/earth_field.hpp"
#include "calibration/result.hpp"

namespace helmcal::calibration {

struct AcceptanceBounds {
  double scale_min = 0.5;
  double scale_max = 2.0;
  double cubic_abs_max = 0.05;
  double orthogonality_abs_max = 0.2;
  double offset_abs_max = 10.0;
  double residual_to_floor_max = 3.0;
  double spread_min = 0.25;
  // The trivial solution (B -> 0, |A| -> 1: every corrected point the same unit vector). Its
  // signature is in the directions, not the residual (which it makes perfect): the mean of the
  // corrected unit vectors has length near 1 (0 for a full sphere, 0.75 for a 60 deg cap), or a
  // scale has shrunk to a fraction of the closed-form start's.
  double collapse_resultant_max = 0.9;
  double collapse_scale_ratio_min = 0.25;
};

// Empty when the fit is not the trivial solution, else the refusal with what it saw.
std::string collapse_problem(const FitResult& fit, const std::vector<Vec3>& corrected,
                             const AcceptanceBounds& bounds = {});

// The smallest principal standard deviation of a point cloud (normalised units).
double smallest_spread(const std::vector<Vec3>& points);

Verdict judge(const FitResult& fit, const std::vector<Vec3>& corrected, double residual_to_floor,
              const AcceptanceBounds& bounds = {});

// The verdict a run's report leads with: the fit's own verdict, qualified by how the run ended and
// by the Earth-field checks. An accepted fit from a run that did not finish, or with a failed
// check, is a warning, not an acceptance: the constants may be good, but someone must look first.
// A run that failed before any calibration is a rejection, not merely "no calibration".
enum class RunVerdictLevel { accepted, warning, rejected, no_calibration };

struct RunVerdict {
  RunVerdictLevel level = RunVerdictLevel::no_calibration;
  std::string title;                 // the banner's one line
  std::vector<std::string> reasons;  // the fit's reasons, then the run's, then the failed checks
};

// fit: the calibration's verdict, when there is one. run_outcome: how the run ended ("done",
// "failed", "aborted", "running"; empty when unknown, e.g. the folder of `helmcal calibrate`).
RunVerdict judge_run(const std::optional<Verdict>& fit, const std::string& run_outcome,
                     const std::string& run_reason, const std::vector<Check>& field_checks);

}  // namespace helmcal::calibration
