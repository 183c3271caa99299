#include "report/figures_playback.hpp"

#include <algorithm>
#include <cmath>

#include "report/svg_plot.hpp"

namespace helmcal::report {
namespace {

// One colour per axis in every playback figure.
const std::string kAxisColour[3] = {"#d62728", "#2ca02c", "#1f77b4"};
const char* kAxisName[3] = {"x", "y", "z"};

std::pair<double, double> range_of(const std::vector<double>& v) {
  if (v.empty()) return {0.0, 1.0};
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  if (!(*hi > *lo)) return {*lo - 1.0, *lo + 1.0};
  return {*lo, *hi};
}

// The y range of several vector series, padded by 5 %, never empty.
std::pair<double, double> y_range(std::initializer_list<const std::vector<Vec3>*> series) {
  double lo = INFINITY, hi = -INFINITY;
  for (const auto* s : series) {
    for (const Vec3& p : *s) {
      for (int i = 0; i < 3; ++i) {
        if (!std::isfinite(p(i))) continue;
        lo = std::min(lo, p(i));
        hi = std::max(hi, p(i));
      }
    }
  }
  if (!(hi >= lo)) return {-1.0, 1.0};
  const double pad = std::max(0.05 * (hi - lo), 1e-3);
  return {lo - pad, hi + pad};
}

std::vector<double> axis_of(const std::vector<Vec3>& v, int i) {
  std::vector<double> out;
  out.reserve(v.size());
  for (const Vec3& p : v) out.push_back(p(i));
  return out;
}

}  // namespace

std::string figure_playback_field(const PlaybackView& v) {
  SvgPlot plot("fig-play-field", kFigureWidthPx, kFigureHeightPx, "Commanded and measured field, coil frame");
  const auto [t0, t1] = range_of(v.t_s);
  const auto [y0, y1] = y_range({&v.commanded_ut, &v.reference_ut});
  plot.set_axes({"time since the playback started (s)", t0, t1}, {"field (µT)", y0, y1});
  std::vector<LegendEntry> legend;
  for (int i = 0; i < 3; ++i) {
    plot.line(v.t_s, axis_of(v.commanded_ut, i), kAxisColour[i], 2.2);
    plot.line(v.t_s, axis_of(v.reference_ut, i), "#222222", 1.0, "4,3");
    legend.push_back({std::string("commanded ") + kAxisName[i] + " (R · target)", kAxisColour[i]});
  }
  legend.push_back({"measured (reference)", "#222222", LegendEntry::Kind::DashedLine});
  plot.legend(legend);
  return plot.render();
}

std::string figure_playback_tracking(const PlaybackView& v) {
  SvgPlot plot("fig-play-tracking", kFigureWidthPx, kFigureHeightPx,
               "Tracking error, reference − commanded: rms " + format_fixed(v.tracking_rms_norm_ut, 4) + " µT");
  std::vector<Vec3> error;
  for (std::size_t i = 0; i < v.t_s.size(); ++i) error.push_back(v.reference_ut[i] - v.commanded_ut[i]);
  const auto [t0, t1] = range_of(v.t_s);
  const auto [y0, y1] = y_range({&error});
  plot.set_axes({"time since the playback started (s)", t0, t1}, {"reference − commanded (µT)", y0, y1});
  plot.hline(0.0, "#888888", "2,2");
  std::vector<LegendEntry> legend;
  for (int i = 0; i < 3; ++i) {
    plot.line(v.t_s, axis_of(error, i), kAxisColour[i], 1.4);
    legend.push_back({std::string(kAxisName[i]) + ": rms " + format_fixed(v.tracking_rms_ut(i), 4) + " µT",
                      kAxisColour[i]});
  }
  plot.legend(legend);
  return plot.render();
}

std::string figure_playback_jitter(const PlaybackView& v) {
  SvgPlot plot("fig-play-jitter", kFigureWidthPx, kFigureHeightPx,
               "Update timing error |t_actual − t_scheduled|: p99 " + format_fixed(v.timing_p99_ms, 2) + " ms, max " +
                   format_fixed(v.timing_max_ms, 2) + " ms");
  const double extent = std::max(v.timing_max_ms * 1.05, 1.0);
  const int bins = std::clamp(static_cast<int>(std::sqrt(static_cast<double>(v.lateness_ms.size())) * 1.5), 8, 60);
  const double width = extent / bins;
  std::vector<int> counts(bins, 0);
  for (double ms : v.lateness_ms) ++counts[std::clamp(static_cast<int>(std::abs(ms) / width), 0, bins - 1)];
  const int most = counts.empty() ? 1 : *std::max_element(counts.begin(), counts.end());
  // A log count axis: the tail (a few late updates) is what matters and would be invisible.
  plot.set_axes({"|t_actual − t_scheduled| (ms)", 0.0, extent}, {"updates per bin (count)", 0.5, most * 2.0, true});
  for (int b = 0; b < bins; ++b) {
    if (counts[b] > 0) plot.rect(b * width, 0.5, (b + 1) * width, counts[b], "#2166ac", 0.75, "#ffffff");
  }
  plot.vline(v.timing_p99_ms, "#e08214", "5,3");
  plot.vline(v.timing_max_ms, "#d62728", "5,3");
  plot.legend({{std::to_string(v.lateness_ms.size()) + " updates", "#2166ac", LegendEntry::Kind::Band},
               {"p99 " + format_fixed(v.timing_p99_ms, 2) + " ms", "#e08214", LegendEntry::Kind::DashedLine},
               {"max " + format_fixed(v.timing_max_ms, 2) + " ms", "#d62728", LegendEntry::Kind::DashedLine}});
  return plot.render();
}

std::string figure_playback_sensor(const PlaybackView& v) {
  SvgPlot plot("fig-play-sensor", kFigureWidthPx, kFigureHeightPx, "The sensor's raw reading against the applied field");
  const auto [t0, t1] = range_of(v.t_s);
  const auto [y0, y1] = y_range({&v.sensor_ut, &v.target_ut});
  plot.set_axes({"time since the playback started (s)", t0, t1}, {"field (µT)", y0, y1});
  std::vector<LegendEntry> legend;
  for (int i = 0; i < 3; ++i) {
    plot.line(v.t_s, axis_of(v.sensor_ut, i), kAxisColour[i], 1.6);
    plot.line(v.t_s, axis_of(v.target_ut, i), "#222222", 1.0, "4,3");
    legend.push_back({std::string("sensor ") + kAxisName[i] + " (raw, sensor frame)", kAxisColour[i]});
  }
  legend.push_back({"applied (target, fixture frame)", "#222222", LegendEntry::Kind::DashedLine});
  plot.legend(legend);
  return plot.render();
}

std::string figure_playback_check(const PlaybackCheckSeries& c) {
  std::string title = "Calibrated sensor (" + c.method + " model) − applied field: rms " +
                      format_fixed(c.rms_norm_ut, 3) + " µT";
  if (c.heading) title += ", worst heading " + format_fixed(c.heading->max_deg, 2) + "°";
  SvgPlot plot("fig-play-check-" + c.method, kFigureWidthPx, kFigureHeightPx, title);
  const auto [t0, t1] = range_of(c.t_s);
  const auto [y0, y1] = y_range({&c.error_ut});
  plot.set_axes({"time since the playback started (s)", t0, t1}, {"corrected − target (µT)", y0, y1});
  plot.hline(0.0, "#888888", "2,2");
  std::vector<LegendEntry> legend;
  for (int i = 0; i < 3; ++i) {
    plot.line(c.t_s, axis_of(c.error_ut, i), kAxisColour[i], 1.4);
    legend.push_back({std::string(kAxisName[i]) + ": rms " + format_fixed(c.rms_ut(i), 3) + " µT", kAxisColour[i]});
  }
  plot.legend(legend);
  return plot.render();
}

std::string figure_ground_track(const PlaybackView& v) {
  SvgPlot plot("fig-play-track", kFigureWidthPx, 420, "Ground track of the profile's orbit (geodetic, WGS-84)");
  plot.set_axes({"longitude (°)", -180.0, 180.0}, {"latitude (°)", -90.0, 90.0});
  plot.hline(0.0, "#bbbbbb", "2,2");
  plot.vline(0.0, "#bbbbbb", "2,2");
  // A jump of more than 180 deg between samples is the antimeridian: a new segment, not a line
  // across the whole frame.
  std::vector<double> lon, lat;
  for (std::size_t i = 0; i < v.track_lon_deg.size(); ++i) {
    if (!lon.empty() && std::abs(v.track_lon_deg[i] - lon.back()) > 180.0) {
      plot.line(lon, lat, "#2166ac", 1.8);
      lon.clear();
      lat.clear();
    }
    lon.push_back(v.track_lon_deg[i]);
    lat.push_back(v.track_lat_deg[i]);
  }
  if (!lon.empty()) plot.line(lon, lat, "#2166ac", 1.8);
  if (!v.track_lon_deg.empty()) {
    plot.marker(v.track_lon_deg.front(), v.track_lat_deg.front(), "#1b7837", 5.0);
    plot.marker(v.track_lon_deg.back(), v.track_lat_deg.back(), "#d62728", 5.0);
  }
  plot.legend({{"track", "#2166ac"},
               {"start", "#1b7837", LegendEntry::Kind::Marker},
               {"end", "#d62728", LegendEntry::Kind::Marker}});
  return plot.render();
}

}  // namespace helmcal::report
