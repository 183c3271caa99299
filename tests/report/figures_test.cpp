#include "report/figures.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <regex>
#include <string>
#include <utility>
#include <vector>

#include "calibration/preprocess.hpp"
#include "report/svg_plot.hpp"
#include "report_test_support.hpp"

namespace helmcal::report {
namespace {

using test::point_samples;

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

// The histogram's bars as drawn: each bar's interval of calibrated error (µT) and the count its
// height stands for, read back from the SVG through its own tick labels.
struct DrawnBar {
  double lo_ut, hi_ut, count;
  double edge_ut;  // how well an edge is known: pixels are written to a hundredth
};

double attribute_of(const std::string& element, const std::string& name) {
  const std::regex re(name + "=\"([-0-9.]+)\"");
  std::smatch m;
  if (!std::regex_search(element, m, re)) return std::nan("");
  return std::stod(m[1]);
}

// Tick positions (px) and values of one axis: `anchor` "middle" for x, "end" for y.
std::vector<std::pair<double, double>> ticks_of(const std::string& svg, const std::string& anchor, const std::string& at) {
  std::vector<std::pair<double, double>> ticks;
  const std::regex re("<text x=\"([-0-9.]+)\" y=\"([-0-9.]+)\" text-anchor=\"" + anchor + "\">([-0-9.e+]+)</text>");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), re); it != std::sregex_iterator(); ++it)
    ticks.emplace_back(std::stod((*it)[at == "x" ? 1 : 2]), std::stod((*it)[3]));
  return ticks;
}

std::vector<DrawnBar> drawn_histogram(const std::string& svg) {
  // Pixel to value on each axis, from its first and last tick label (y labels sit 4 px low).
  const auto xt = ticks_of(svg, "middle", "x");
  const auto yt = ticks_of(svg, "end", "y");
  EXPECT_GE(xt.size(), 2u);
  EXPECT_GE(yt.size(), 2u);
  if (xt.size() < 2 || yt.size() < 2) return {};
  const double ut_per_px = (xt.back().second - xt.front().second) / (xt.back().first - xt.front().first);
  const auto x_ut = [&](double px) { return xt.front().second + (px - xt.front().first) * ut_per_px; };
  const double count_per_px = (yt.back().second - yt.front().second) / (yt.front().first - yt.back().first);
  std::vector<DrawnBar> bars;
  const std::regex rect("<rect [^>]*fill=\"#2166ac\" fill-opacity=\"0.75\" stroke=\"#ffffff\"[^>]*/>");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), rect); it != std::sregex_iterator(); ++it) {
    const std::string e = it->str();
    const double x = attribute_of(e, "x"), w = attribute_of(e, "width"), h = attribute_of(e, "height");
    bars.push_back({x_ut(x), x_ut(x + w), h * count_per_px, 0.02 * std::abs(ut_per_px)});
  }
  return bars;
}

TEST_F(FiguresTest, HistogramCountsEveryPointAndMarksTheFloor) {
  const std::string svg = figure_residual_histogram(*points_, report_->noise_floor_ut);
  expect_figure(svg, "hist", {"(µT)", "count", "noise floor", "200 points"});
  // Every point in exactly one bar, each bar as tall as the points in its interval: the drawn
  // counts are whole numbers that add up to the 200 points, bar by bar.
  const std::vector<DrawnBar> bars = drawn_histogram(svg);
  ASSERT_FALSE(bars.empty());
  double total = 0.0;
  for (const DrawnBar& b : bars) {
    const double edge_ut = b.edge_ut;
    EXPECT_NEAR(b.count, std::round(b.count), 0.05) << "a bar of a fraction of a point";
    total += b.count;
    long surely_inside = 0, maybe_inside = 0;
    for (const PointError& p : *points_) {
      if (p.after_ut > b.lo_ut + edge_ut && p.after_ut < b.hi_ut - edge_ut) ++surely_inside;
      if (p.after_ut > b.lo_ut - edge_ut && p.after_ut < b.hi_ut + edge_ut) ++maybe_inside;
    }
    EXPECT_GE(std::round(b.count), surely_inside) << "bar " << b.lo_ut << " to " << b.hi_ut << " uT";
    EXPECT_LE(std::round(b.count), maybe_inside) << "bar " << b.lo_ut << " to " << b.hi_ut << " uT";
  }
  EXPECT_NEAR(total, static_cast<double>(points_->size()), 0.5);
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
