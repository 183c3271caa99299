#include "report/figures.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "calibration/paper.hpp"
#include "report/svg_plot.hpp"

namespace helmcal::report {
namespace {

// One palette for the whole report, so "raw" and "calibrated" look the same in every figure.
const std::string kRawColour = "#7f7f7f";
const std::string kOffsetsColour = "#e08214";
const std::string kCalibratedColour = "#2166ac";
const std::string kFloorColour = "#1b7837";


std::string solver_note(const std::string& solver) {
  return solver.empty() ? std::string() : " (solver " + solver + ")";
}

std::vector<double> iterations_of(const std::vector<calibration::HistoryEntry>& history) {
  std::vector<double> x;
  for (const auto& h : history) x.push_back(h.iteration);
  return x;
}

std::pair<double, double> x_range(const std::vector<double>& x) {
  if (x.empty()) return {0.0, 1.0};
  const auto [lo, hi] = std::minmax_element(x.begin(), x.end());
  return {*lo, *hi > *lo ? *hi : *lo + 1.0};
}

}  // namespace

std::string figure_learning(const std::vector<calibration::HistoryEntry>& history,
                            const calibration::ErrorStats& before, double field_ut,
                            const std::string& solver) {
  SvgPlot plot("fig-learning", kFigureWidthPx, kFigureHeightPx,
               "Normalised error during learning" + solver_note(solver));
  const std::vector<double> x = iterations_of(history);
  const auto [x0, x1] = x_range(x);
  const double before_std = field_ut > 0.0 ? before.std_ut / field_ut : 0.0;
  double y0 = std::min(before.delta_min, -before_std);
  double y1 = std::max(before.delta_max, before_std);
  for (const auto& h : history) {
    y0 = std::min(y0, h.delta_min);
    y1 = std::max(y1, h.delta_max);
  }
  const double pad = 0.05 * (y1 - y0 > 0.0 ? y1 - y0 : 1.0);
  plot.set_axes({"iteration (epoch or LM step)", x0, x1},
                {"normalised error δ = T − 1 (1 = field magnitude)", y0 - pad, y1 + pad});

  // Uncalibrated data: the same at every iteration.
  plot.band({x0, x1}, {before.delta_min, before.delta_min}, {before.delta_max, before.delta_max},
            kRawColour, 0.25);
  plot.hline(before_std, kRawColour, "6,3");
  plot.hline(-before_std, kRawColour, "6,3");

  std::vector<double> lo, hi, sp, sm;
  for (const auto& h : history) {
    lo.push_back(h.delta_min);
    hi.push_back(h.delta_max);
    sp.push_back(h.delta_std);
    sm.push_back(-h.delta_std);
  }
  if (x.size() == 1) {  // a one-entry history still shows as a visible band
    plot.marker(x[0], hi[0], kCalibratedColour, 3.5);
    plot.marker(x[0], lo[0], kCalibratedColour, 3.5);
  }
  plot.band(x, lo, hi, kCalibratedColour, 0.35);
  plot.line(x, sp, kCalibratedColour, 1.8);
  plot.line(x, sm, kCalibratedColour, 1.8);
  plot.hline(0.0, "#222");
  plot.legend({{"δm uncalibrated: min..max", kRawColour, LegendEntry::Kind::Band},
               {"δm uncalibrated: ±std", kRawColour, LegendEntry::Kind::DashedLine},
               {"δc corrected: min..max", kCalibratedColour, LegendEntry::Kind::Band},
               {"δc corrected: ±std", kCalibratedColour, LegendEntry::Kind::Line}});
  return plot.render();
}

std::string figure_learning_std(const std::vector<calibration::HistoryEntry>& history,
                                const calibration::ErrorStats& before, double field_ut,
                                double noise_floor_ut, const std::string& solver) {
  SvgPlot plot("fig-learning-std", kFigureWidthPx, kFigureHeightPx,
               "Spread of the error during learning, log scale" + solver_note(solver));
  const std::vector<double> x = iterations_of(history);
  const auto [x0, x1] = x_range(x);
  const double f = field_ut > 0.0 ? field_ut : 1.0;
  const double before_std = before.std_ut / f;
  const double floor = noise_floor_ut / f;
  std::vector<double> y;
  double lo = floor > 0.0 ? floor : 1.0;
  double hi = before_std > 0.0 ? before_std : 1.0;
  for (const auto& h : history) {
    y.push_back(std::max(h.delta_std, 1e-12));
    if (h.delta_std > 0.0) lo = std::min(lo, h.delta_std);
    hi = std::max(hi, h.delta_std);
  }
  const double ymin = std::pow(10.0, std::floor(std::log10(lo)));
  const double ymax = std::pow(10.0, std::ceil(std::log10(hi * 1.01)));
  plot.set_axes({"iteration (epoch or LM step)", x0, x1},
                {"std of δ (normalised, log scale)", ymin, ymax, true});
  if (before_std > 0.0) plot.hline(before_std, kRawColour, "6,3");
  if (floor > 0.0) plot.hline(floor, kFloorColour, "2,3");
  plot.line(x, y, kCalibratedColour, 2.0);
  for (std::size_t i = 0; i < x.size() && x.size() <= 60; ++i) plot.marker(x[i], y[i], kCalibratedColour, 2.5);
  plot.legend({{"uncalibrated std (" + format_fixed(before.std_ut, 3) + " µT)", kRawColour,
                LegendEntry::Kind::DashedLine},
               {"corrected std", kCalibratedColour, LegendEntry::Kind::Line},
               {"expected noise floor (" + format_fixed(noise_floor_ut, 3) + " µT)", kFloorColour,
                LegendEntry::Kind::DashedLine}});
  return plot.render();
}

std::string figure_error_map(const std::vector<PointError>& points, bool after,
                             const std::string& id, const std::string& title) {
  SvgPlot plot(id, kFigureWidthPx, 420, title);
  plot.reserve_right_px(96);
  plot.set_axes({"azimuth atan2(y, x) (deg)", -180.0, 180.0},
                {"elevation asin(z / |B|) (deg)", -90.0, 90.0});
  auto error_of = [after](const PointError& p) { return after ? p.after_ut : p.before_ut; };
  double limit = 0.0;
  for (const auto& p : points) limit = std::max(limit, std::abs(error_of(p)));
  if (!(limit > 0.0)) limit = 1.0;
  // Round the colour limit up to a tick-friendly value so the bar's ends carry labels.
  const double step = nice_ticks(0.0, limit, 3).size() > 1 ? nice_ticks(0.0, limit, 3)[1] : limit;
  limit = std::ceil(limit / step - 1e-9) * step;
  const auto colour = [limit](double e) { return diverging_colour(0.5 + 0.5 * e / limit).hex(); };

  // Interpolated background: inverse-distance weighting by angle on the sphere, on 6-degree cells.
  constexpr double kDeg = std::numbers::pi / 180.0;
  std::vector<std::array<double, 3>> unit;
  for (const auto& p : points) {
    unit.push_back({std::cos(p.lat_deg * kDeg) * std::cos(p.lon_deg * kDeg),
                    std::cos(p.lat_deg * kDeg) * std::sin(p.lon_deg * kDeg),
                    std::sin(p.lat_deg * kDeg)});
  }
  constexpr double kCellDeg = 6.0;
  if (!points.empty()) {
    for (double lat = -90.0; lat < 90.0; lat += kCellDeg) {
      for (double lon = -180.0; lon < 180.0; lon += kCellDeg) {
        const double clat = (lat + kCellDeg / 2) * kDeg, clon = (lon + kCellDeg / 2) * kDeg;
        const double u[3] = {std::cos(clat) * std::cos(clon), std::cos(clat) * std::sin(clon),
                             std::sin(clat)};
        double wsum = 0.0, esum = 0.0;
        for (std::size_t i = 0; i < points.size(); ++i) {
          const double dot = u[0] * unit[i][0] + u[1] * unit[i][1] + u[2] * unit[i][2];
          const double angle = std::acos(std::clamp(dot, -1.0, 1.0)) + 1e-3;
          const double w = 1.0 / (angle * angle * angle);
          wsum += w;
          esum += w * error_of(points[i]);
        }
        plot.rect(lon, lat, lon + kCellDeg + 0.05, lat + kCellDeg + 0.05, colour(esum / wsum));
      }
    }
  }
  for (const auto& p : points) plot.marker(p.lon_deg, p.lat_deg, colour(error_of(p)), 3.2);
  plot.colour_bar(-limit, limit, std::string(after ? "calibrated" : "uncalibrated") +
                                     " error |B| − F (µT)",
                  diverging_colour);
  return plot.render();
}

std::string figure_residual_histogram(const std::vector<PointError>& points, double noise_floor_ut) {
  SvgPlot plot("fig-residual", kFigureWidthPx, kFigureHeightPx,
               "Calibrated residual against the expected noise floor");
  double extent = 4.0 * noise_floor_ut;
  for (const auto& p : points) extent = std::max(extent, std::abs(p.after_ut));
  if (!(extent > 0.0)) extent = 1.0;
  extent *= 1.05;
  const int bins = std::clamp(static_cast<int>(std::sqrt(static_cast<double>(points.size())) * 1.5), 8, 40);
  const double width = 2.0 * extent / bins;
  std::vector<int> counts(bins, 0);
  for (const auto& p : points) {
    const int b = std::clamp(static_cast<int>((p.after_ut + extent) / width), 0, bins - 1);
    ++counts[b];
  }
  const int most = counts.empty() ? 1 : *std::max_element(counts.begin(), counts.end());
  // Expected counts per bin for a normal distribution of the noise-floor sigma.
  std::vector<double> gx, gy;
  const double n = static_cast<double>(points.size());
  double gmax = 0.0;
  if (noise_floor_ut > 0.0) {
    for (int i = 0; i <= 200; ++i) {
      const double e = -extent + 2.0 * extent * i / 200.0;
      const double pdf = std::exp(-0.5 * e * e / (noise_floor_ut * noise_floor_ut)) /
                         (noise_floor_ut * std::sqrt(2.0 * std::numbers::pi));
      gx.push_back(e);
      gy.push_back(n * width * pdf);
      gmax = std::max(gmax, gy.back());
    }
  }
  plot.set_axes({"calibrated error |B| − F per point (µT)", -extent, extent},
                {"points per bin (count)", 0.0, std::max<double>(most, gmax) * 1.15 + 0.5});
  for (int b = 0; b < bins; ++b) {
    if (counts[b] == 0) continue;
    plot.rect(-extent + b * width, 0.0, -extent + (b + 1) * width, counts[b], kCalibratedColour,
              0.75, "#ffffff");
  }
  plot.line(gx, gy, kFloorColour, 2.0);
  if (noise_floor_ut > 0.0) {
    plot.vline(noise_floor_ut, kFloorColour, "5,3");
    plot.vline(-noise_floor_ut, kFloorColour, "5,3");
  }
  plot.legend({{"calibrated residual (" + std::to_string(points.size()) + " points)",
                kCalibratedColour, LegendEntry::Kind::Band},
               {"normal, σ = noise floor " + format_fixed(noise_floor_ut, 3) + " µT", kFloorColour,
                LegendEntry::Kind::Line},
               {"±1σ noise floor", kFloorColour, LegendEntry::Kind::DashedLine}});
  return plot.render();
}

std::string figure_heading_error(const std::vector<PointError>& points) {
  SvgPlot plot("fig-heading", kFigureWidthPx, kFigureHeightPx, "Heading error against heading");
  double lo = 1.0, hi = 1.0;
  for (const auto& p : points) {
    if (!p.heading) continue;
    for (double e : {p.heading->raw_error_deg, p.heading->offsets_error_deg, p.heading->all_error_deg}) {
      if (std::abs(e) > 0.0) lo = std::min(lo, std::abs(e));
      hi = std::max(hi, std::abs(e));
    }
  }
  const double ymax = std::pow(10.0, std::ceil(std::log10(hi * 1.01)));
  // Four decades are enough to read raw, offsets-only and calibrated apart; smaller errors sit on
  // the bottom axis.
  const double ymin = std::max(std::pow(10.0, std::floor(std::log10(lo))), ymax * 1e-4);
  plot.set_axes({"heading of the applied field, atan2(by, bx) (deg)", 0.0, 360.0},
                {"|heading error| (deg, log scale)", ymin, ymax, true});
  const auto floor_at = [ymin](double e) { return std::max(std::abs(e), ymin); };
  for (const auto& p : points) {
    if (!p.heading) continue;
    plot.marker(p.heading->heading_deg, floor_at(p.heading->raw_error_deg), kRawColour, 2.6, "none");
  }
  for (const auto& p : points) {
    if (!p.heading) continue;
    plot.marker(p.heading->heading_deg, floor_at(p.heading->offsets_error_deg), kOffsetsColour, 2.6, "none");
  }
  for (const auto& p : points) {
    if (!p.heading) continue;
    plot.marker(p.heading->heading_deg, floor_at(p.heading->all_error_deg), kCalibratedColour, 2.6, "none");
  }
  plot.legend({{"raw", kRawColour, LegendEntry::Kind::Marker},
               {"offsets only", kOffsetsColour, LegendEntry::Kind::Marker},
               {"all constants", kCalibratedColour, LegendEntry::Kind::Marker}});
  return plot.render();
}

std::string figure_heading_worst_case(const HeadingWorstCase& worst) {
  SvgPlot plot("fig-heading-worst", kFigureWidthPx, kFigureHeightPx,
               "Worst-case heading error: this run against the paper");
  using namespace calibration::paper;
  const double top = std::max({worst.raw_deg, worst.offsets_deg, worst.all_deg, kHeadingRawDeg});
  plot.set_axes({"correction applied", 0.0, 3.0}, {"worst-case |heading error| (deg)", 0.0, top * 1.15});
  plot.set_x_categories({{0.5, "raw"}, {1.5, "offsets only"}, {2.5, "all constants"}});
  const double run[3] = {worst.raw_deg, worst.offsets_deg, worst.all_deg};
  const double paper_deg[3] = {kHeadingRawDeg, kHeadingOffsetsOnlyDeg, kHeadingAllDeg};
  const std::string colours[3] = {kRawColour, kOffsetsColour, kCalibratedColour};
  for (int i = 0; i < 3; ++i) {
    plot.rect(i + 0.12, 0.0, i + 0.48, run[i], colours[i], 0.9);
    plot.label(i + 0.30, run[i] + top * 0.02, format_fixed(run[i], 1) + "°");
    plot.rect(i + 0.52, 0.0, i + 0.88, paper_deg[i], "#ffffff", 1.0, "#222");
    plot.label(i + 0.70, paper_deg[i] + top * 0.02, format_fixed(paper_deg[i], 1) + "°");
  }
  plot.legend({{"this run (" + std::to_string(worst.points) + " points)", kCalibratedColour,
                LegendEntry::Kind::Band},
               {"paper, Kliment et al. 2016 (white bars)", "#222", LegendEntry::Kind::Line}});
  return plot.render();
}

}  // namespace helmcal::report
