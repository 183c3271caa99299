#include "calibration/calibrate.hpp"

#include <limits>
#include <string>

#include "calibration/acceptance.hpp"
#include "calibration/coverage.hpp"
#include "calibration/cross_validation.hpp"
#include "calibration/error_stats.hpp"
#include "calibration/heading.hpp"
#include "calibration/inverse_model.hpp"
#include "calibration/noise_choice.hpp"
#include "calibration/noise_floor.hpp"
#include "calibration/preprocess.hpp"
#include "calibration/solvers.hpp"
#include "common/error.hpp"

namespace helmcal::calibration {

namespace {

void add_heading(CalibrationReport& report, const PreparedData& data, const Constants& k) {
  std::vector<Vec3> applied;
  for (const auto& a : data.applied) {
    if (!a) return;  // heading error only where every point's applied field is known
    applied.push_back(*a);
  }
  const Vec3 hard_iron = distort(k, Vec3::Zero());
  std::vector<Vec3> offsets_only, full;
  for (const Vec3& x : data.raw) {
    offsets_only.push_back(x - hard_iron);
    full.push_back(correct(k, x));
  }
  report.heading_before = heading_error(data.raw, applied);
  report.heading_offsets_only = heading_error(offsets_only, applied);
  report.heading_after = heading_error(full, applied);
}

// The applied field's directions when every point has one (what the coils covered), else the
// readings' seen from the hard-iron centre of the closed-form start. Not the raw readings: with
// an offset comparable with the field they all point roughly the offset's way, and a recording
// turned through every octant looked like a cap.
std::vector<Vec3> directions(const PreparedData& data, const Vec3& centre) {
  std::vector<Vec3> out;
  out.reserve(data.raw.size());
  for (const auto& a : data.applied) {
    if (!a) {
      out.clear();
      for (const Vec3& x : data.raw) out.push_back(x - centre);
      return out;
    }
    out.push_back(*a);
  }
  return out;
}

}  // namespace

CalibrationReport calibrate(const std::vector<Sample>& samples, const CalibrationOptions& options) {
  validate(options);
  const PreparedData data = prepare(samples, options.field_ut, options.seed);
  if (data.rows_used == 0)
    throw InputError("no usable rows (" + std::to_string(samples.size()) + " read, " +
                     std::to_string(data.rejected_non_finite) + " not finite, " +
                     std::to_string(data.rejected_overflow) +
                     " overflowed): measure a sweep of field vectors over the sphere");
  const int points = static_cast<int>(data.raw.size());
  if (points < kMinimumPoints)
    throw InputError(std::to_string(points) + " distinct points, fewer than the " +
                     std::to_string(kMinimumPoints) + " the 12 constants need (12 + 1 for the noise); " +
                     "measure more field directions over the sphere (the paper uses 200)");

  CalibrationReport report;
  report.field_ut = options.field_ut;
  report.samples_used = data.rows_used;
  report.points = points;
  report.rejected_non_finite = data.rejected_non_finite;
  report.rejected_overflow = data.rejected_overflow;
  report.fit = options.solver == "sgd" ? solve_sgd(data.raw, options) : solve_lm(data.raw, options);

  std::vector<Vec3> corrected;
  corrected.reserve(data.raw.size());
  for (const Vec3& x : data.raw) corrected.push_back(correct(report.fit.constants, x));
  report.before = error_stats(magnitude_deltas(data.raw), options.field_ut);
  report.after = error_stats(magnitude_deltas(corrected), options.field_ut);

  const NoiseChoice noise = choose_noise(options, data);
  report.noise_sigma_ut = noise.sigma_ut;
  report.noise_source = noise.source;
  report.noise_floor_ut = noise_floor_ut(report.fit.constants, data.raw, data.samples_per_point,
                                         report.noise_sigma_ut, kParameterCount);
  report.residual_to_floor = report.noise_floor_ut > 0.0
                                 ? report.after.std_ut / report.noise_floor_ut
                                 : std::numeric_limits<double>::infinity();
  add_heading(report, data, report.fit.constants);
  AcceptanceBounds bounds;
  bounds.cubic_abs_max = options.max_cubic;
  bounds.scale_min = options.scale_min;
  bounds.scale_max = options.scale_max;
  report.verdict = judge(report.fit, corrected, report.residual_to_floor, bounds);
  // Coverage is the first cause: a fit on part of the sphere breaks the other bounds as a result.
  report.coverage = coverage(directions(data, report.fit.start_centre));
  if (const std::string problem = coverage_problem(report.coverage); !problem.empty()) {
    report.verdict.reasons.insert(report.verdict.reasons.begin(), problem);
    report.verdict.accepted = false;
  }
  // On the averaged points (a few hundred), not the raw samples: five refits stay cheap. A
  // flagged fit is a warning, not a rejection (docs/calibration.md says why).
  report.cross_validation = cross_validate_scalar(data.raw, options, report.fit.constants);
  return report;
}

}  // namespace helmcal::calibration
