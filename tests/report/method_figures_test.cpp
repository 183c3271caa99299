// The report's method comparison figures: heading error per method and the vector residual map.
// The per-point figures must agree with calibration.json's metrics (same points, same heading
// definition), and a run folder shows them only when the vector or ellipsoid method ran.
#include "report/method_figures.hpp"

#include <gtest/gtest.h>

#include "calibration/ellipsoid.hpp"
#include "calibration/inverse_model.hpp"
#include "calibration/preprocess.hpp"
#include "calibration/rotation.hpp"
#include "calibration/vector_calibration.hpp"
#include "runfolder/calibration_file.hpp"
#include "runfolder/dataset_file.hpp"
#include "report/run_report.hpp"
#include "report/svg_plot.hpp"
#include "report/run_view.hpp"
#include "runfolder/combine_file.hpp"
#include "report_test_support.hpp"

namespace helmcal::report {
namespace {

namespace fs = std::filesystem;
using calibration::Vec3;

using test::count;

// The Table I sensor mounted 1.7 deg about (1, 2, 3): the element sees R^T b of the applied field b
// (fixture frame), which dataset.csv records.
std::vector<calibration::Sample> mounted_samples(int points, double noise_ut, std::uint64_t seed) {
  calibration::testing::SimulationSpec spec;
  spec.points = points;
  spec.noise_ut = noise_ut;
  spec.seed = seed;
  spec.mounting = calibration::rotation_exp(Vec3(1, 2, 3).normalized() * 1.7 * std::numbers::pi / 180.0);
  return calibration::testing::simulate(spec);
}

calibration::CalibrationReport all_methods(const std::vector<calibration::Sample>& samples) {
  calibration::CalibrationOptions options;
  options.field_ut = 60.0;
  auto r = calibration::calibrate(samples, options);
  r.vector = calibration::calibrate_vector(samples, options);
  r.ellipsoid = calibration::calibrate_ellipsoid(samples, options);
  return r;
}

using test::point_samples;

std::vector<double> values(const std::vector<MethodPoint>& points, std::optional<double> MethodPoint::*m) {
  std::vector<double> out;
  for (const auto& p : points)
    if (p.*m) out.push_back(*(p.*m));
  return out;
}

TEST(MethodPoints, AgreeWithTheMetricsOfCalibrationJson) {
  const auto samples = mounted_samples(200, 0.15, 31);
  const auto c = all_methods(samples);
  const auto points = compute_method_points(c, point_samples(samples), Vec3::Zero());
  ASSERT_EQ(points.size(), 200u);
  const auto scalar = summarise(values(points, &MethodPoint::scalar_heading_error_deg));
  const auto vector = summarise(values(points, &MethodPoint::vector_heading_error_deg));
  const auto ellipsoid = summarise(values(points, &MethodPoint::ellipsoid_heading_error_deg));
  const auto residual = summarise(values(points, &MethodPoint::vector_residual_ut));
  ASSERT_TRUE(scalar && vector && ellipsoid && residual && c.heading_after);
  EXPECT_NEAR(scalar->worst, c.heading_after->max_deg, 1e-9);
  EXPECT_NEAR(scalar->rms, c.heading_after->rms_deg, 1e-9);
  EXPECT_NEAR(vector->worst, c.vector->metrics.heading_max_deg, 1e-9);
  EXPECT_NEAR(vector->rms, c.vector->metrics.heading_rms_deg, 1e-9);
  EXPECT_NEAR(ellipsoid->worst, c.ellipsoid->metrics.heading_max_deg, 1e-9);
  EXPECT_NEAR(residual->rms, c.vector->metrics.rms_ut, 1e-9);
  EXPECT_NEAR(residual->worst, c.vector->metrics.max_ut, 1e-9);
  // The mounting rotation: the scalar fit cannot see it, the vector fit removes it.
  EXPECT_GT(scalar->worst, 1.0);
  EXPECT_LT(vector->worst, 0.6);
}

TEST(MethodPoints, TheResidualFieldLeftInTheDatasetIsPartOfWhatTheSensorSaw) {
  auto samples = mounted_samples(60, 0.0, 32);
  const auto c = all_methods(samples);
  const auto clean = compute_method_points(c, point_samples(samples), Vec3::Zero());
  const auto shifted = compute_method_points(c, point_samples(samples), Vec3(0.3, 0.0, 0.0));
  ASSERT_EQ(clean.size(), shifted.size());
  for (std::size_t i = 0; i < clean.size(); ++i) {
    EXPECT_LT(*clean[i].vector_residual_ut, 1e-6);
    EXPECT_NEAR(*shifted[i].vector_residual_ut, 0.3, 1e-6);
  }
}

TEST(MethodFigures, HeadingByMethodHasOneMarkerPerPointAndMethodAndTheStatsInTheLegend) {
  const auto samples = mounted_samples(200, 0.15, 33);
  const auto c = all_methods(samples);
  const auto points = compute_method_points(c, point_samples(samples), Vec3::Zero());
  const std::string svg = figure_heading_by_method(points);
  EXPECT_EQ(test::xml_problems_of_text(svg, "heading-methods"), "");
  const int with_heading = static_cast<int>(values(points, &MethodPoint::scalar_heading_error_deg).size());
  ASSERT_GT(with_heading, 100);
  EXPECT_EQ(count(svg, "<circle"), 3 * with_heading + 3) << "three methods and three legend markers";
  const auto vector = summarise(values(points, &MethodPoint::vector_heading_error_deg));
  EXPECT_NE(svg.find("vector: rms " + format_fixed(vector->rms, 3) + "°, worst " +
                     format_fixed(vector->worst, 3) + "°"), std::string::npos) << svg.substr(0, 400);
  EXPECT_NE(svg.find("scalar: rms"), std::string::npos);
  EXPECT_NE(svg.find("ellipsoid: rms"), std::string::npos);
  EXPECT_NE(svg.find("(deg)"), std::string::npos) << "axis labels carry units";
}

TEST(MethodFigures, VectorMapHasOneDotPerPointAndItsColourBar) {
  const auto samples = mounted_samples(200, 0.15, 34);
  const auto c = all_methods(samples);
  const auto points = compute_method_points(c, point_samples(samples), Vec3::Zero());
  const std::string svg = figure_vector_residual_map(points, c.coverage);
  EXPECT_EQ(test::xml_problems_of_text(svg, "vector-map"), "");
  EXPECT_EQ(count(svg, "<circle"), 200 + 2) << "one dot per point and two legend markers";
  EXPECT_NE(svg.find("colour-bar"), std::string::npos);
  EXPECT_NE(svg.find("(µT)"), std::string::npos);
  EXPECT_NE(svg.find("worst " + format_fixed(c.vector->metrics.max_ut, 3) + " µT"), std::string::npos);
  EXPECT_NE(svg.find("largest empty cap " + format_fixed(c.coverage.largest_empty_cap_deg, 0)), std::string::npos);
}

TEST(MethodFigures, NoVectorFitNoMap) {
  const auto samples = mounted_samples(60, 0.15, 35);
  auto c = all_methods(samples);
  c.vector.reset();
  const auto points = compute_method_points(c, point_samples(samples), Vec3::Zero());
  EXPECT_EQ(figure_vector_residual_map(points, c.coverage), "");
  EXPECT_NE(figure_heading_by_method(points), "") << "scalar and ellipsoid still compared";
}

// A calibrate-only folder (calibration.json, dataset.csv), as `helmcal calibrate --method all`
// and the campaign's calibrate step leave it.
void make_folder(const fs::path& dir, bool all) {
  const auto samples = mounted_samples(200, 0.15, 36);
  calibration::CalibrationOptions options;
  options.field_ut = 60.0;
  const auto c = all ? all_methods(samples) : calibration::calibrate(samples, options);
  runfolder::write_calibration_json((dir / "calibration.json").string(), c);
  runfolder::write_dataset((dir / "dataset.csv").string(), samples);
}

TEST(RunReportMethods, MethodAllShowsBothNewFigures) {
  test::TempDir dir("report-methods-all");
  make_folder(dir.path(), true);
  write_run_report(dir.path().string());
  for (const char* f : {"heading_methods.svg", "vector_residual_map.svg"}) {
    const fs::path p = dir.path() / "figures" / f;
    ASSERT_TRUE(fs::exists(p)) << f;
    EXPECT_EQ(test::xml_problems(p), "") << f;
  }
  const std::string html = test::read_text(dir.path() / "report.html");
  EXPECT_EQ(count(html, "id=\"fig-heading-methods-clip\""), 1);
  EXPECT_EQ(count(html, "id=\"fig-vector-map-clip\""), 1);
  EXPECT_NE(html.find("Methods compared"), std::string::npos);
}

// In a campaign the vector fit's residual field e is part of what the sensor saw; dataset.csv's
// average keeps combine.json's residual_factor of it (diag(-1,1,1)/3 for the paper's three
// orientations, zero for four), and the per-point residual is taken against that.
TEST(RunReportMethods, TheVectorResidualCountsWhatTheDatasetKeptOfTheResidualField) {
  const auto samples = mounted_samples(60, 0.0, 37);  // noise-free: e is the only residual
  auto c = all_methods(samples);
  const Vec3 e_ut(0.9, -0.6, 0.5);
  c.vector->residual_field_ut = e_ut;
  const Eigen::Matrix3d three = Eigen::Matrix3d(Vec3(-1, 1, 1).asDiagonal()) / 3.0;
  const std::vector<std::pair<std::string, Eigen::Matrix3d>> cases = {
      {"three_orientation_average", three}, {"four_orientation_average", Eigen::Matrix3d::Zero()}};
  for (const auto& [method, factor] : cases) {
    test::TempDir dir("report-methods-combine");
    runfolder::write_calibration_json((dir.path() / "calibration.json").string(), c);
    runfolder::write_dataset((dir.path() / "dataset.csv").string(), samples);
    runfolder::CombineFile combine;
    combine.field_ut = 60.0;
    combine.used_for_dataset = method;
    combine.methods.push_back({});
    combine.methods.back().method = method;
    combine.methods.back().residual_factor = factor;
    test::write_text(dir.path() / "combine.json", runfolder::file_text(combine));
    const RunView view = load_run_view(dir.path().string());
    ASSERT_EQ(view.method_points.size(), 60u) << method;
    for (const MethodPoint& p : view.method_points)
      EXPECT_NEAR(*p.vector_residual_ut, (factor * e_ut).norm(), 1e-6) << method;
  }
}

TEST(RunReportMethods, AScalarOnlyRunHasNoVectorMap) {
  test::TempDir dir("report-methods-scalar");
  make_folder(dir.path(), false);
  write_run_report(dir.path().string());
  EXPECT_TRUE(fs::exists(dir.path() / "figures" / "heading_error.svg")) << "the scalar figures stay";
  EXPECT_FALSE(fs::exists(dir.path() / "figures" / "vector_residual_map.svg"));
  EXPECT_FALSE(fs::exists(dir.path() / "figures" / "heading_methods.svg"));
  const std::string html = test::read_text(dir.path() / "report.html");
  EXPECT_EQ(html.find("fig-vector-map"), std::string::npos);
}

}  // namespace
}  // namespace helmcal::report
