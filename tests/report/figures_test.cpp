#include "report/figures.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "calibration/preprocess.hpp"
#include "report/svg_plot.hpp"
#include "report_test_support.hpp"

namespace helmcal::report {
namespace {

std::vector<PointSample> point_samples(const std::vector<calibration::Sample>& samples) {
  const auto prepared = calibration::prepare(samples, 60.0, 1);
  std::vector<PointSample> out;
  for (std::size_t i = 0; i < prepared.raw.size(); ++i) {
    out.push_back({prepared.raw[i] * 60.0, *prepared.applied[i] * 60.0});
  }
  return out;
}

class FiguresTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    samples_ = new std::vector<calibration::Sample>(test::simulated_samples(200, 0.15));
    report_ = new calibration::CalibrationReport(test::simulated_report(*samples_));
    points_ = new std::vector<PointError>(
        compute_point_errors(report_->fit.constants, 60.0, point_samples(*samples_)));
  }
  static void TearDownTestSuite() {
    delete samples_;
    delete report_;
    delete points_;
  }
  static std::vector<calibration::Sample>* samples_;
  static calibration::CalibrationReport* report_;
  static std::vector<PointError>* points_;
};
std::vector<calibration::Sample>* FiguresTest::samples_ = nullptr;
calibration::CalibrationReport* FiguresTest::report_ = nullptr;
std::vector<PointError>* FiguresTest::points_ = nullptr;

TEST_F(FiguresTest, PointErrorsAgreeWithTheCalibrationMetrics) {
  ASSERT_EQ(points_->size(), 200u);
  double lo = 1e9, hi = -1e9, lo_after = 1e9, hi_after = -1e9;
  for (const auto& p : *points_) {
    lo = std::min(lo, p.before_ut);
    hi = std::max(hi, p.before_ut);
    lo_after = std::min(lo_after, p.after_ut);
    hi_after = std::max(hi_after, p.after_ut);
  }
  EXPECT_NEAR(hi - lo, report_->before.pp_ut, 1e-9);
  EXPECT_NEAR(hi_after - lo_after, report_->after.pp_ut, 1e-9);
  EXPECT_NEAR(lo, report_->before.delta_min * 60.0, 1e-9);
}

TEST_F(FiguresTest, WorstCaseHeadingMatchesTheCalibrationCore) {
  const auto worst = heading_worst_case(*points_);
  ASSERT_TRUE(worst.has_value());
  ASSERT_TRUE(report_->heading_before && report_->heading_offsets_only && report_->heading_after);
  EXPECT_NEAR(worst->raw_deg, report_->heading_before->max_deg, 1e-9);
  EXPECT_NEAR(worst->offsets_deg, report_->heading_offsets_only->max_deg, 1e-9);
  EXPECT_NEAR(worst->all_deg, report_->heading_after->max_deg, 1e-9);
  EXPECT_GT(worst->raw_deg, 10.0 * worst->all_deg);  // the paper's sensor: 71.9 against 2.9
}

TEST_F(FiguresTest, PointsSitWhereTheAppliedFieldPoints) {
  const auto dirs = calibration::equal_area_points(200);
  // The first point is the near-north one (z = 1 - 1/200): elevation about 84 deg.
  double top = -90.0;
  for (const auto& p : *points_) top = std::max(top, p.lat_deg);
  EXPECT_NEAR(top, std::asin(dirs[0].z()) * 180.0 / M_PI, 1e-9);
}

void expect_figure(const std::string& svg, const std::string& tag,
                   const std::vector<std::string>& texts) {
  EXPECT_EQ(test::xml_problems_of_text(svg, tag), "") << tag;
  EXPECT_GT(svg.size(), 2000u) << tag;
  for (const auto& t : texts) EXPECT_NE(svg.find(t), std::string::npos) << tag << " lacks " << t;
}

TEST_F(FiguresTest, LearningFiguresAreWellFormedAndLabelled) {
  ASSERT_FALSE(report_->fit.history.empty());
  expect_figure(figure_learning(report_->fit.history, report_->before, 60.0, "lm"), "learning",
                {"iteration", "normalised error", "uncalibrated", "corrected", "<polygon"});
  expect_figure(figure_learning_std(report_->fit.history, report_->before, 60.0,
                                    report_->noise_floor_ut, "lm"),
                "learning-std", {"log scale", "noise floor", "<polyline"});
}

TEST_F(FiguresTest, ErrorMapsHaveAColourBarInMicroteslaAndEveryPointMarked) {
  for (bool after : {false, true}) {
    const std::string svg = figure_error_map(*points_, after, "m", "map");
    expect_figure(svg, after ? "map-after" : "map-before",
                  {"azimuth", "(deg)", "elevation", "error |B| − F (µT)", "colour-bar"});
    std::size_t circles = 0;
    for (std::size_t at = 0; (at = svg.find("<circle", at)) != std::string::npos; ++at) ++circles;
    EXPECT_EQ(circles, points_->size());
  }
}

TEST_F(FiguresTest, HistogramCountsEveryPointAndMarksTheFloor) {
  const std::string svg = figure_residual_histogram(*points_, report_->noise_floor_ut);
  expect_figure(svg, "hist", {"(µT)", "count", "noise floor", "200 points"});
}

TEST_F(FiguresTest, HeadingFiguresShowThePaperComparison) {
  const auto worst = heading_worst_case(*points_);
  ASSERT_TRUE(worst);
  expect_figure(figure_heading_error(*points_), "heading", {"heading", "(deg", "raw", "offsets only", "all constants"});
  expect_figure(figure_heading_worst_case(*worst), "worst",
                {"71.9°", "6.0°", "2.9°", format_fixed(worst->raw_deg, 1) + "°", "paper"});
}

TEST(FiguresEmpty, DegenerateInputStillGivesValidSvg) {
  calibration::ErrorStats none;
  expect_figure(figure_learning({}, none, 60.0, ""), "empty-learning", {"iteration"});
  expect_figure(figure_learning_std({}, none, 60.0, 0.0, ""), "empty-std", {"iteration"});
  expect_figure(figure_error_map({}, true, "e", "empty"), "empty-map", {"azimuth"});
  expect_figure(figure_residual_histogram({}, 0.0), "empty-hist", {"count"});
}

}  // namespace
}  // namespace helmcal::report
