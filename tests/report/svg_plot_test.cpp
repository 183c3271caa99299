#include "report/svg_plot.hpp"

#include <gtest/gtest.h>

#include "report_test_support.hpp"

namespace helmcal::report {
namespace {

TEST(NiceTicks, CoverTheRangeWithOneTwoFiveSteps) {
  const auto t = nice_ticks(-0.43, 0.48, 6);
  ASSERT_GE(t.size(), 4u);
  EXPECT_GE(t.front(), -0.43);
  EXPECT_LE(t.back(), 0.48);
  const double step = t[1] - t[0];
  for (std::size_t i = 1; i < t.size(); ++i) EXPECT_NEAR(t[i] - t[i - 1], step, 1e-12);
  EXPECT_NEAR(step, 0.2, 1e-12);
  EXPECT_EQ(nice_ticks(0.0, 360.0, 6).back(), 300.0);  // raw step 60 -> 100: 0, 100, 200, 300
  EXPECT_TRUE(nice_ticks(1.0, 1.0, 5).empty());
}

TEST(XmlEscape, EscapesMarkup) {
  EXPECT_EQ(xml_escape("a<b & \"c\" 'd'>"), "a&lt;b &amp; &quot;c&quot; &#39;d&#39;&gt;");
}

TEST(FormatFixed, NoNegativeZero) {
  EXPECT_EQ(format_fixed(-0.0001, 2), "0.00");
  EXPECT_EQ(format_fixed(-1.25, 1), "-1.2");  // printf rounding to even
  EXPECT_EQ(format_fixed(54.2791, 3), "54.279");
}

TEST(DivergingColour, WhiteInTheMiddleBlueAndRedAtTheEnds) {
  EXPECT_EQ(diverging_colour(0.5).hex(), "#f7f7f7");
  EXPECT_GT(diverging_colour(0.0).b, diverging_colour(0.0).r);
  EXPECT_GT(diverging_colour(1.0).r, diverging_colour(1.0).b);
}

TEST(SvgPlot, RendersWellFormedSvgWithAxisLabelsLegendAndColourBar) {
  SvgPlot plot("t1", 400, 300, "Title <with> & markup");
  plot.reserve_right_px(90);
  plot.set_axes({"x (µT)", -1.0, 1.0}, {"count (1)", 1e-3, 10.0, true});
  plot.line({-1, 0, 1}, {0.01, 1, 5}, "#123456");
  plot.band({-1, 1}, {0.1, 0.1}, {1, 1}, "#654321", 0.3);
  plot.marker(0.5, 2.0, "#ff0000", 3);
  plot.rect(-0.5, 0.01, 0.5, 0.1, "#00ff00");
  plot.legend({{"a & b", "#123456"}, {"band", "#654321", LegendEntry::Kind::Band}});
  plot.colour_bar(-2, 2, "error (µT)", diverging_colour);
  const std::string svg = plot.render();
  EXPECT_EQ(test::xml_problems_of_text(svg, "plot"), "");
  EXPECT_NE(svg.find("x (µT)"), std::string::npos);
  EXPECT_NE(svg.find("count (1)"), std::string::npos);
  EXPECT_NE(svg.find("Title &lt;with&gt; &amp; markup"), std::string::npos);
  EXPECT_NE(svg.find("a &amp; b"), std::string::npos);
  EXPECT_NE(svg.find("error (µT)"), std::string::npos);
  EXPECT_NE(svg.find(">0.001<"), std::string::npos);  // log ticks are decades
  EXPECT_NE(svg.find("clip-path=\"url(#t1-clip)\""), std::string::npos);
}

TEST(SvgPlot, MapsDataToPixelsInsideThePlotArea) {
  SvgPlot plot("t2", 500, 400, "");
  plot.set_axes({"x", 0.0, 10.0}, {"y", 0.0, 1.0});
  EXPECT_LT(plot.px_x(0.0), plot.px_x(10.0));
  EXPECT_GT(plot.px_y(0.0), plot.px_y(1.0));  // SVG y grows downwards
  EXPECT_NEAR(plot.px_x(5.0), (plot.px_x(0.0) + plot.px_x(10.0)) / 2, 1e-9);
}

}  // namespace
}  // namespace helmcal::report
