#pragma once
// calibration.json: the result of a calibration, for `helmcal apply`, `helmcal report` and the
// flight software's header export. Keys (constants in the paper's normalised Table I units):
//   schema_version (runfolder/schema.hpp), helmcal_version, field_ut, solver {name, iterations, converged, stop_reason},
//   constants {C:[x,y,z], B:[x,y,z], A:[x,y,z], O:{yx, zy, zx}}, sigma (same shape),
//   metrics {before, after} each {delta_min, delta_max, pp_ut, std_ut, mean_ut},
//   noise_floor_ut, noise_sigma_ut, noise_source, residual_to_floor, residual_sigma,
//   accepted, reasons [..], points, samples_used, rejected {non_finite, overflow},
//   parameter_order [Cx..Ozx], covariance and correlation (12x12, that order),
//   history [{iteration, delta_min, delta_max, delta_std, loss}],
//   heading {before, offsets_only, after} each {max_deg, rms_deg}, when the applied field is known.
// Non-finite numbers are written as null and read back as NaN.
#include <string>

#include "calibration/result.hpp"

namespace helmcal::report {

// Atomic: temp file + rename, so a reader never sees half a file. JobError if it cannot write.
void write_calibration_json(const std::string& path, const calibration::CalibrationReport& report);

// The JSON text itself (what write_calibration_json writes).
std::string calibration_json_text(const calibration::CalibrationReport& report);

// InputError "FILE: ..." naming the missing or malformed key.
calibration::CalibrationReport read_calibration_json(const std::string& path);

}  // namespace helmcal::report
