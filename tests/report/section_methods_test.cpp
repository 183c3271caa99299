// report.html's methods table: only when a second method ran, one row per method with its
// in-sample and held-out residual, and a flagged cross-validation marked as such.
#include <gtest/gtest.h>

#include "report/html_sections.hpp"
#include "report/svg_plot.hpp"
#include "report_test_support.hpp"

namespace helmcal::report {
namespace {

using test::count;

TEST(SectionMethods, AbsentWhenOnlyTheScalarFitRan) {
  const auto r = test::simulated_report(test::simulated_samples(40, 0.15));
  EXPECT_EQ(html::methods_section(r), "");
}

TEST(SectionMethods, OneRowPerMethodWithTheHeldOutResidual) {
  auto r = test::simulated_report(test::simulated_samples(40, 0.15));
  ASSERT_TRUE(r.cross_validation);
  r.vector = calibration::VectorReport{};
  r.vector->rotation_angle_deg = 1.7;
  r.vector->rotation_sigma_deg = calibration::Vec3(0.011, 0.012, 0.013);
  r.vector->cross_validation = calibration::CrossValidation{};
  r.vector->cross_validation->held_out_rms_ut = 0.4321;
  r.vector->cross_validation->overfit = true;
  r.ellipsoid = calibration::EllipsoidReport{};
  const std::string html = html::methods_section(r);
  EXPECT_EQ(count(html, "<tr><td>"), 3) << html;
  EXPECT_NE(html.find("<td>scalar</td>"), std::string::npos);
  EXPECT_NE(html.find("<td>vector</td>"), std::string::npos);
  EXPECT_NE(html.find("<td>ellipsoid</td>"), std::string::npos);
  EXPECT_NE(html.find("0.4321"), std::string::npos) << "the vector's held-out rms";
  EXPECT_NE(html.find(format_fixed(r.cross_validation->held_out_rms_ut, 4)), std::string::npos);
  EXPECT_NE(html.find("1.700"), std::string::npos) << "the alignment angle";
  EXPECT_NE(html.find("0.013"), std::string::npos) << "its sigma";
  EXPECT_EQ(count(html, "flagged</strong>"), 1) << "only the vector fit is flagged";
}

}  // namespace
}  // namespace helmcal::report
