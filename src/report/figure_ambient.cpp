#include "report/figure_ambient.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>

#include "report/svg_plot.hpp"
#include "runfolder/measurements_file.hpp"

namespace helmcal::report {
namespace {

// "2026-12-25T00:40:12.345Z" (the rows' time) in seconds since the epoch; NaN when it is not that.
double epoch_s(const std::string& text) {
  std::tm tm{};
  int ms = 0;
  if (std::sscanf(text.c_str(), "%d-%d-%dT%d:%d:%d.%dZ", &tm.tm_year, &tm.tm_mon, &tm.tm_mday, &tm.tm_hour, &tm.tm_min,
                  &tm.tm_sec, &ms) != 7) {
    return NAN;
  }
  tm.tm_year -= 1900;
  tm.tm_mon -= 1;
  return static_cast<double>(timegm(&tm)) + ms / 1000.0;
}

}  // namespace

AmbientSeries load_ambient_series(const std::string& measurements_path) {
  AmbientSeries s;
  const std::vector<runfolder::MeasurementRow> rows = runfolder::read_measurements(measurements_path);
  if (rows.empty()) return s;
  const std::string& primary = rows.front().sensor;
  double t0 = NAN;
  std::string last_point;
  for (const runfolder::MeasurementRow& r : rows) {
    if (r.sensor != primary || !r.ambient_ut || !r.ambient_spread_ut) continue;
    const std::string point = r.orientation + "/" + std::to_string(r.point);
    if (point == last_point) continue;  // one value per point: every row of a point carries it
    last_point = point;
    const double t = epoch_s(r.time);
    if (!std::isfinite(t)) continue;
    if (!std::isfinite(t0)) t0 = t;
    s.t_s.push_back(t - t0);
    s.change_ut.push_back(*r.ambient_ut);
    s.spread_ut.push_back(*r.ambient_spread_ut);
  }
  return s;
}

std::string figure_ambient(const AmbientSeries& s, std::optional<double> threshold_ut) {
  static const std::string kColour[3] = {"#d62728", "#2ca02c", "#1f77b4"};
  static const char* kName[3] = {"x", "y", "z"};
  SvgPlot plot("fig-ambient", kFigureWidthPx, kFigureHeightPx, "Ambient change at the monitor, d = m − K_m I − E_m");
  double lo = 0, hi = 0;
  std::vector<double> magnitude;
  for (const Eigen::Vector3d& d : s.change_ut) {
    lo = std::min(lo, d.minCoeff());
    hi = std::max({hi, d.maxCoeff(), d.norm()});
    magnitude.push_back(d.norm());
  }
  if (threshold_ut) hi = std::max(hi, *threshold_ut);
  const double pad = std::max(0.05 * (hi - lo), 1e-3);
  const double t1 = s.t_s.empty() ? 1.0 : std::max(s.t_s.back(), 1e-3);
  plot.set_axes({"time since the first point (s)", 0.0, t1}, {"ambient change (µT)", lo - pad, hi + pad});
  plot.hline(0.0, "#888888", "2,2");
  std::vector<LegendEntry> legend;
  for (int i = 0; i < 3; ++i) {
    std::vector<double> axis;
    for (const Eigen::Vector3d& d : s.change_ut) axis.push_back(d(i));
    plot.line(s.t_s, axis, kColour[i], 1.2);
    legend.push_back({std::string("d ") + kName[i] + " (coil frame)", kColour[i]});
  }
  plot.line(s.t_s, magnitude, "#222222", 1.8);
  legend.push_back({"|d|", "#222222"});
  if (threshold_ut) {
    plot.hline(*threshold_ut, "#e08214", "5,3");
    legend.push_back({"ambient.threshold_ut " + format_fixed(*threshold_ut, 3) + " µT", "#e08214",
                      LegendEntry::Kind::DashedLine});
  }
  plot.legend(legend);
  return plot.render();
}

}  // namespace helmcal::report
