// The keys of each run-folder file, as users, scripts and the report read them. A key renamed or
// dropped in a writer fails here; a key added must be added to its list (and to docs/report.md).
#include <gtest/gtest.h>

#include "golden_keys.hpp"
#include "key_paths.hpp"
#include "runfolder/calibration_file.hpp"
#include "sample_files.hpp"

namespace helmcal::runfolder {
namespace {

using nlohmann::json;
using test::Keys;

// The cross_validation block's keys below its own name (scalar, vector and ellipsoid alike).
const Keys kCrossValidationKeys = {"",          ".expected_ratio",   ".flagged", ".folds_used",
                                   ".held_out_rms_ut", ".in_sample_rms_ut", ".limit_ratio",
                                   ".parameters", ".ratio", ".residuals"};

// The key paths of `all` that start with `prefix`.
Keys under(const Keys& all, const std::string& prefix) {
  Keys out;
  for (const std::string& k : all)
    if (k.rfind(prefix, 0) == 0) out.push_back(k.substr(prefix.size()));
  return out;
}

TEST(GoldenKeys, EarthFieldJson) {
  EXPECT_EQ(test::key_paths(json(test::sample_earth_field())), test::kEarthFieldKeys);
}

TEST(GoldenKeys, CageJson) {
  EXPECT_EQ(test::key_paths(json(test::sample_cage())), test::kCageKeys);
}

TEST(GoldenKeys, PlaybackJson) {
  EXPECT_EQ(test::key_paths(json(test::sample_playback())), test::kPlaybackKeys);
}

TEST(GoldenKeys, CombineJson) {
  EXPECT_EQ(test::key_paths(json(test::sample_combine())), test::kCombineKeys);
}

TEST(GoldenKeys, RunJson) {
  EXPECT_EQ(test::key_paths(json(test::sample_run())), test::kRunKeys);
}

TEST(GoldenKeys, SelfTestJson) {
  EXPECT_EQ(test::key_paths(json(test::sample_self_test())), test::kSelfTestKeys);
}

TEST(GoldenKeys, CalibrationJson) {
  calibration::CalibrationReport r;
  r.fit.history.push_back({0, -0.47, 0.43, 0.25, 1.0});
  r.heading_before = calibration::HeadingStats{56.2, 20.1};
  r.heading_offsets_only = calibration::HeadingStats{5.1, 2.0};
  r.heading_after = calibration::HeadingStats{0.3, 0.08};
  r.cross_validation = calibration::CrossValidation{};
  Keys expected = {"accepted", "constants", "correlation", "covariance", "coverage", "coverage.grid_fraction",
                   "coverage.largest_empty_cap_deg", "field_source", "field_ut", "heading", "heading.after",
                   "heading.after.max_deg", "heading.after.rms_deg", "heading.before", "heading.before.max_deg",
                   "heading.before.rms_deg", "heading.offsets_only", "heading.offsets_only.max_deg",
                   "heading.offsets_only.rms_deg", "helmcal_version", "history", "history[].delta_max",
                   "history[].delta_min", "history[].delta_std", "history[].iteration", "history[].loss", "metrics",
                   "metrics.after", "metrics.before", "noise_floor_ut", "noise_sigma_ut", "noise_source",
                   "parameter_order", "points", "reasons", "rejected", "rejected.non_finite", "rejected.overflow",
                   "residual_sigma", "residual_to_floor", "samples_used", "schema_version", "sigma", "solver",
                   "start_centre_ut", "start_method",
                   "solver.converged", "solver.iterations", "solver.name", "solver.stop_reason"};
  for (const std::string& k : kCrossValidationKeys) expected.push_back("cross_validation" + k);
  for (const char* set : {"constants", "sigma"}) {
    for (const char* k : {"A", "B", "C", "O", "O.yx", "O.zx", "O.zy"}) expected.push_back(std::string(set) + "." + k);
  }
  for (const char* when : {"after", "before"}) {
    for (const char* k : {"delta_max", "delta_min", "mean_ut", "pp_ut", "std_ut"}) {
      expected.push_back(std::string("metrics.") + when + "." + k);
    }
  }
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(test::key_paths(json::parse(runfolder::calibration_json_text(r))), expected);
}

// --field-igrf's place and date, only when the field came from IGRF-14.
TEST(GoldenKeys, CalibrationJsonFieldIgrf) {
  calibration::CalibrationReport r;
  const Keys without = test::key_paths(json::parse(runfolder::calibration_json_text(r)));
  EXPECT_TRUE(under(without, "field_igrf").empty());
  r.field_source = "igrf";
  r.field_place = calibration::FieldPlace{48.15, 17.11, 0.14, "2025-06-01", 2025.41};
  const Keys keys = test::key_paths(json::parse(runfolder::calibration_json_text(r)));
  EXPECT_EQ(under(keys, "field_igrf"),
            (Keys{"", ".altitude_km", ".date", ".decimal_year", ".latitude_deg", ".longitude_deg"}));
}

TEST(GoldenKeys, CalibrationJsonMethodsCrossValidation) {
  calibration::CalibrationReport r;
  r.vector = calibration::VectorReport{};
  r.vector->cross_validation = calibration::CrossValidation{};
  r.ellipsoid = calibration::EllipsoidReport{};
  r.ellipsoid->cross_validation = calibration::CrossValidation{};
  const Keys keys = test::key_paths(json::parse(runfolder::calibration_json_text(r)));
  EXPECT_EQ(under(keys, "vector.cross_validation"), kCrossValidationKeys);
  EXPECT_EQ(under(keys, "ellipsoid.cross_validation"), kCrossValidationKeys);
  EXPECT_TRUE(under(keys, "cross_validation").empty()) << "no scalar block when it did not run";
}

}  // namespace
}  // namespace helmcal::runfolder
