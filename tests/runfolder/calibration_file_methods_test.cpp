// calibration.json's vector, ellipsoid and coverage blocks: written when computed, read back
// exactly, and absent (with every old key kept) when only the scalar fit ran.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "runfolder/calibration_file.hpp"
#include "report/report_test_support.hpp"

namespace helmcal::runfolder {
namespace {

calibration::VectorReport some_vector() {
  calibration::VectorReport v;
  v.fit.solver = "lm-vector";
  v.fit.iterations = 6;
  v.fit.converged = true;
  v.fit.constants = calibration::Constants::paper_table1();
  v.fit.sigma.B = calibration::Vec3(0.001, 0.002, 0.003);
  v.rotation << 0.99, -0.1, 0.02, 0.1, 0.99, -0.03, -0.02, 0.03, 0.999;
  v.rotation_axis = calibration::Vec3(0.2673, 0.5345, 0.8018);
  v.rotation_angle_deg = 1.7;
  v.rotation_sigma_deg = calibration::Vec3(0.01, 0.02, 0.03);
  v.residual_field_ut = calibration::Vec3(0.9, -0.6, 0.5);
  v.residual_field_sigma_ut = calibration::Vec3(0.006, 0.007, 0.008);
  v.metrics = {0.25, 0.7, 0.1, 0.3};
  v.noise_floor_ut = 0.24;
  v.verdict.accepted = false;
  v.verdict.reasons = {"one", "two"};
  return v;
}

TEST(CalibrationJsonMethods, VectorAndEllipsoidRoundTrip) {
  report::test::TempDir dir("cal-json-methods");
  calibration::CalibrationReport r = report::test::simulated_report(report::test::simulated_samples(40, 0.15));
  r.vector = some_vector();
  calibration::EllipsoidReport e;
  e.offset_ut = calibration::Vec3(1.5, -2.5, 3.5);
  e.matrix << 1.1, 0.01, 0.02, 0.01, 0.9, 0.03, 0.02, 0.03, 1.05;
  e.metrics = {0.09, 0.5, 0.8, 1.2};
  r.ellipsoid = e;
  const std::string path = (dir.path() / "calibration.json").string();
  runfolder::write_calibration_json(path, r);
  const auto back = runfolder::read_calibration_json(path);
  ASSERT_TRUE(back.vector && back.ellipsoid);
  const auto& v = *back.vector;
  EXPECT_EQ(v.fit.solver, "lm-vector");
  EXPECT_EQ(v.fit.iterations, 6);
  EXPECT_EQ(v.rotation, r.vector->rotation);
  EXPECT_EQ(v.rotation_axis, r.vector->rotation_axis);
  EXPECT_EQ(v.rotation_sigma_deg, r.vector->rotation_sigma_deg);
  EXPECT_EQ(*v.residual_field_ut, *r.vector->residual_field_ut);
  EXPECT_EQ(v.fit.constants.to_vector(), r.vector->fit.constants.to_vector());
  EXPECT_EQ(v.fit.sigma.B, r.vector->fit.sigma.B);
  EXPECT_EQ(v.metrics.heading_max_deg, 0.3);
  EXPECT_FALSE(v.verdict.accepted);
  EXPECT_EQ(v.verdict.reasons, r.vector->verdict.reasons);
  EXPECT_EQ(back.ellipsoid->offset_ut, e.offset_ut);
  EXPECT_EQ(back.ellipsoid->matrix, e.matrix);
  EXPECT_EQ(back.ellipsoid->metrics.rms_ut, 0.8);
  EXPECT_EQ(back.coverage.grid_fraction, r.coverage.grid_fraction);
}

calibration::CrossValidation some_cross_validation(double held_out_rms_ut, bool flagged) {
  calibration::CrossValidation cv;
  cv.in_sample_rms_ut = 0.125;
  cv.held_out_rms_ut = held_out_rms_ut;
  cv.ratio = held_out_rms_ut / cv.in_sample_rms_ut;
  cv.expected_ratio = 1.0625;
  cv.limit_ratio = 1.25;
  cv.residuals = 120;
  cv.parameters = 15;
  cv.folds_used = 4;
  cv.overfit = flagged;
  return cv;
}

void expect_same(const calibration::CrossValidation& a, const calibration::CrossValidation& b) {
  EXPECT_EQ(a.in_sample_rms_ut, b.in_sample_rms_ut);
  EXPECT_EQ(a.held_out_rms_ut, b.held_out_rms_ut);
  EXPECT_EQ(a.ratio, b.ratio);
  EXPECT_EQ(a.expected_ratio, b.expected_ratio);
  EXPECT_EQ(a.limit_ratio, b.limit_ratio);
  EXPECT_EQ(a.residuals, b.residuals);
  EXPECT_EQ(a.parameters, b.parameters);
  EXPECT_EQ(a.folds_used, b.folds_used);
  EXPECT_EQ(a.overfit, b.overfit);
}

TEST(CalibrationJsonMethods, CrossValidationOfEachMethodRoundTrips) {
  report::test::TempDir dir("cal-json-cv");
  calibration::CalibrationReport r = report::test::simulated_report(report::test::simulated_samples(40, 0.15));
  ASSERT_TRUE(r.cross_validation) << "calibrate() cross-validates the scalar fit";
  r.vector = some_vector();
  r.vector->cross_validation = some_cross_validation(0.5, true);
  r.ellipsoid = calibration::EllipsoidReport{};
  r.ellipsoid->cross_validation = some_cross_validation(0.140625, false);
  const std::string path = (dir.path() / "calibration.json").string();
  runfolder::write_calibration_json(path, r);
  const auto back = runfolder::read_calibration_json(path);
  ASSERT_TRUE(back.cross_validation && back.vector && back.vector->cross_validation &&
              back.ellipsoid && back.ellipsoid->cross_validation);
  expect_same(*back.cross_validation, *r.cross_validation);
  expect_same(*back.vector->cross_validation, *r.vector->cross_validation);
  expect_same(*back.ellipsoid->cross_validation, *r.ellipsoid->cross_validation);
}

TEST(CalibrationJsonMethods, FileWithoutCrossValidationStillReads) {
  report::test::TempDir dir("cal-json-no-cv");
  calibration::CalibrationReport r = report::test::simulated_report(report::test::simulated_samples(40, 0.15));
  r.cross_validation.reset();
  const std::string path = (dir.path() / "calibration.json").string();
  runfolder::write_calibration_json(path, r);
  EXPECT_FALSE(runfolder::read_calibration_json(path).cross_validation);
}

TEST(CalibrationJsonMethods, ScalarOnlyHasNoMethodBlocksAndKeepsItsKeys) {
  const auto r = report::test::simulated_report(report::test::simulated_samples(40, 0.15));
  const auto j = nlohmann::json::parse(runfolder::calibration_json_text(r));
  EXPECT_FALSE(j.contains("vector"));
  EXPECT_FALSE(j.contains("ellipsoid"));
  for (const char* key : {"schema_version", "field_ut", "solver", "constants", "sigma", "metrics",
                          "noise_floor_ut", "accepted", "reasons", "covariance", "history",
                          "heading", "coverage", "cross_validation"})
    EXPECT_TRUE(j.contains(key)) << key;
}

}  // namespace
}  // namespace helmcal::runfolder
