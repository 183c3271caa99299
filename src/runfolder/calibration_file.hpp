#pragma once
// calibration.json: the result of a calibration, for `helmcal apply`, `helmcal report` and the
// flight software's header export. Keys (constants in the paper's normalised Table I units):
//   schema_version (runfolder/schema.hpp), helmcal_version, field_ut,
//   field_source ('option', 'igrf' or 'campaign') and field_igrf {latitude_deg, longitude_deg,
//   altitude_km, date, decimal_year} when it is 'igrf', start_method ('ellipsoid', 'sphere' or
//   'identity') and start_centre_ut (optional when read: files older than the closed-form start lack them),
//   solver {name, iterations, converged, stop_reason},
//   constants {C:[x,y,z], B:[x,y,z], A:[x,y,z], O:{yx, zy, zx}}, sigma (same shape),
//   metrics {before, after} each {delta_min, delta_max, pp_ut, std_ut, mean_ut},
//   noise_floor_ut, noise_sigma_ut, noise_source, residual_to_floor, residual_sigma,
//   accepted, reasons [..], points, samples_used, rejected {non_finite, overflow},
//   parameter_order [Cx..Ozx], covariance and correlation (12x12, that order),
//   history [{iteration, delta_min, delta_max, delta_std, loss}],
//   heading {before, offsets_only, after} each {max_deg, rms_deg}, when the applied field is known;
//   vector {solver, constants, sigma, rotation {matrix, axis, angle_deg, sigma_deg},
//   residual_field_ut and residual_field_sigma_ut (campaigns), metrics {rms_ut, max_ut,
//   heading_rms_deg, heading_max_deg}, noise_floor_ut, accepted, reasons} when the vector method ran;
//   ellipsoid {offset_ut, matrix, metrics {std_ut, pp_ut, rms_ut, heading_max_deg}} likewise;
//   coverage {largest_empty_cap_deg, grid_fraction} of the point directions (always);
//   cross_validation {in_sample_rms_ut, held_out_rms_ut, ratio, expected_ratio, limit_ratio,
//   residuals, parameters, folds_used, flagged}: the scalar fit's at the top level (always from
//   helmcal calibrate), and the same block inside vector and ellipsoid when they ran.
// Non-finite numbers are written as null and read back as NaN; every finite double is written as
// the shortest text that reads back as the same bits (nlohmann's dump), so a report or an apply
// computes with exactly what calibrate had in memory. A file without schema_version reads as 1.
#include <array>
#include <string>

#include "calibration/result.hpp"

namespace helmcal::runfolder {

struct CalibrationFile {
  static constexpr const char* kFileName = "calibration.json";
  // Every top-level key the writer may write, in its order above: the blocks heading,
  // cross_validation, vector and ellipsoid only when computed, field_igrf only for an IGRF field.
  // The writer writes no other (calibration_json_text checks), the golden test checks the paths.
  static constexpr std::array<const char*, 30> kKeys{
      "schema_version", "helmcal_version", "field_ut", "field_source", "field_igrf", "start_method",
      "start_centre_ut", "solver", "constants", "sigma", "metrics", "noise_floor_ut", "noise_sigma_ut",
      "noise_source", "residual_to_floor", "residual_sigma", "accepted", "reasons", "points", "samples_used",
      "rejected", "parameter_order", "covariance", "correlation", "history", "heading", "coverage",
      "cross_validation", "vector", "ellipsoid"};
};

// Atomic: temp file + rename, so a reader never sees half a file. JobError if it cannot write.
void write_calibration_json(const std::string& path, const calibration::CalibrationReport& report);

// The JSON text itself (what write_calibration_json writes).
std::string calibration_json_text(const calibration::CalibrationReport& report);

// InputError "FILE: ..." naming the missing or malformed key.
calibration::CalibrationReport read_calibration_json(const std::string& path);

}  // namespace helmcal::runfolder
