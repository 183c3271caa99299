#pragma once
// A small hand-written SVG plotting helper: one plot area with linear or log axes, ticks, axis
// labels with units, a legend and an optional colour bar. Plain SVG, no scripts, so a figure
// renders the same in a browser, an image viewer or inlined in report.html.
#include <functional>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

namespace helmcal::report {

// Every figure of the report has the same size, so they line up in the page.
inline constexpr int kFigureWidthPx = 760;
inline constexpr int kFigureHeightPx = 380;

struct Rgb {
  int r = 0;
  int g = 0;
  int b = 0;
  std::string hex() const;
};

// A colour scale: t in [0, 1] -> colour.
using ColourScale = std::function<Rgb(double t)>;
// Blue - white - red, for signed errors centred on zero.
Rgb diverging_colour(double t);
// Dark blue - green - yellow (after viridis), for magnitudes from zero up; readable in grey.
Rgb sequential_colour(double t);

struct AxisSpec {
  std::string label;  // always with the unit, e.g. "error (µT)"
  double min = 0.0;
  double max = 1.0;
  bool log = false;   // decades; min and max must be > 0
};

struct LegendEntry {
  std::string label;
  std::string colour;
  enum class Kind { Line, Band, Marker, DashedLine } kind = Kind::Line;
};

class SvgPlot {
 public:
  // `id` must be unique within a page: several plots are inlined in one HTML document.
  SvgPlot(std::string id, int width_px, int height_px, std::string title);

  void set_axes(AxisSpec x, AxisSpec y);
  // Room right of the plot area, for a colour bar.
  void reserve_right_px(int px) { margin_right_px_ = px; }
  // Tick labels on the x axis in place of numbers (category bar charts): value -> label.
  void set_x_categories(std::vector<std::pair<double, std::string>> ticks);
  // No ticks, grid, axis labels or frame, and narrow margins: for map projections, whose
  // coordinates mean nothing to a reader; the figure draws its own graticule.
  void hide_axes();
  int plot_width_px() const { return width_px_ - margin_left_px_ - margin_right_px_; }
  int plot_height_px() const { return height_px_ - margin_top_px_ - margin_bottom_px_; }

  void line(const std::vector<double>& x, const std::vector<double>& y, const std::string& colour,
            double width_px = 1.6, const std::string& dash = "");
  void band(const std::vector<double>& x, const std::vector<double>& lo,
            const std::vector<double>& hi, const std::string& colour, double opacity);
  void marker(double x, double y, const std::string& fill, double radius_px,
              const std::string& stroke = "#222");
  void rect(double x0, double y0, double x1, double y1, const std::string& fill,
            double opacity = 1.0, const std::string& stroke = "");
  void hline(double y, const std::string& colour, const std::string& dash = "");
  void vline(double x, const std::string& colour, const std::string& dash = "");
  // Text at data coordinates; anchor is "start", "middle" or "end".
  void label(double x, double y, const std::string& text, const std::string& anchor = "middle",
             const std::string& colour = "#222");
  void legend(const std::vector<LegendEntry>& entries);
  void colour_bar(double min, double max, const std::string& label, const ColourScale& scale);

  std::string render() const;  // a standalone <svg> element (no XML prolog)

  double px_x(double x) const;
  double px_y(double y) const;

 private:
  double plot_left() const { return margin_left_px_; }
  double plot_right() const { return width_px_ - margin_right_px_; }
  double plot_top() const { return margin_top_px_; }
  double plot_bottom() const { return height_px_ - margin_bottom_px_; }
  std::string render_axes() const;

  std::string id_;
  int width_px_;
  int height_px_;
  std::string title_;
  AxisSpec x_;
  AxisSpec y_;
  int margin_left_px_ = 72;
  int margin_right_px_ = 20;
  int margin_top_px_ = 34;
  int margin_bottom_px_ = 52;
  std::vector<std::pair<double, std::string>> x_categories_;
  bool axes_hidden_ = false;
  std::ostringstream clipped_;  // drawn inside the plot area only
  std::ostringstream overlay_;  // legend, colour bar: outside the clip
};

// 1-2-5 "nice" tick positions covering [min, max], about `target` of them.
std::vector<double> nice_ticks(double min, double max, int target);
// Escapes &, <, >, " and ' for XML text and attributes.
std::string xml_escape(std::string_view text);
// Short decimal form for tick labels and tables ("0.25", "1e-05").
std::string format_number(double value, int significant = 4);
// Fixed decimals ("54.279").
std::string format_fixed(double value, int decimals);

}  // namespace helmcal::report
