// report.html: the page around the sections (html_sections.hpp), and the figures.
#include "report/html_report.hpp"

#include <sstream>

#include "calibration/paper.hpp"
#include "report/figures.hpp"
#include "report/figure_ambient.hpp"
#include "report/figures_playback.hpp"
#include "report/html_sections.hpp"
#include "report/html_text.hpp"
#include "report/method_figures.hpp"
#include "report/report_css.hpp"
#include "report/svg_plot.hpp"

namespace helmcal::report {
namespace {

using html::esc;

std::string figure_block(const std::string& svg, const std::string& caption) {
  return "<figure>" + svg + "<figcaption>" + caption + "</figcaption></figure>\n";
}

std::string with_prolog(const std::string& svg) {
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n" + svg;
}

// Heading error per method and the vector residual map, when a second method ran.
template <typename Add>
void add_method_figures(const RunView& v, Add& add) {
  if (v.method_points.empty()) return;
  const auto& c = *v.calibration;
  if (const std::string svg = figure_heading_by_method(v.method_points); !svg.empty()) {
    add("heading_methods.svg", svg,
        "Heading error per point for each method that ran, against the applied field (within 60° of "
        "the x-y plane); the vector fit's is in the fixture frame, so it includes the mounting "
        "rotation the scalar and ellipsoid fits cannot see. rms and worst over the drawn points of "
        "dataset.csv (in a campaign each averages every orientation and sample, so they are "
        "smaller than the table's, which are over the fit's own un-averaged samples).");
  }
  if (const std::string svg = figure_vector_residual_map(v.method_points, c.coverage); !svg.empty()) {
    add("vector_residual_map.svg", svg,
        "Vector fit residual per point at the applied field's direction (equal-area projection): "
        "where the dots are bright the fit is worst; where there are none, no direction was measured. "
        "The points of dataset.csv, against the field the fit says the sensor saw (the applied field "
        "plus what the dataset's average kept of the residual field e).");
  }
}

// The playback figures, in the order the issue lists them: the field, the tracking error, the
// timing, the sensor, each calibration model's check, the ground track.
template <typename Add>
void add_playback_figures(const PlaybackView& p, Add& add) {
  add("playback_field.svg", figure_playback_field(p),
      "Field playback: the field commanded through the coils (R · target, solid) and the reference's reading "
      "(dashed) per coil axis.");
  add("playback_tracking.svg", figure_playback_tracking(p),
      "Tracking error: the reference's reading minus the commanded field, per axis, over every update.");
  add("playback_jitter.svg", figure_playback_jitter(p),
      "When each update was commanded against its schedule: histogram of |t_actual − t_scheduled| (log count).");
  add("playback_sensor.svg", figure_playback_sensor(p),
      "The sensor's raw reading (solid) against the applied field (the target, dashed).");
  for (const auto& c : p.checks) {
    add("playback_check_" + c.method + ".svg", figure_playback_check(c),
        "The sensor corrected with the " + c.method + " calibration minus the applied field, per axis.");
  }
  if (!p.track_lon_deg.empty()) {
    add("playback_ground_track.svg", figure_ground_track(p),
        "The orbit's ground track from the profile's lat_deg and lon_deg columns (helmcal orbit).");
  }
}

// A hil run's sets drawn with the playback's figures: the field asked against the reference's
// reading while it was held, the tracking error, the sensor.
template <typename Add>
void add_hil_figures(const HilView& v, Add& add) {
  add("hil_field.svg", figure_playback_field(v.traces),
      "Hardware in the loop: the field each client set (solid) and the reference's last reading while it was held "
      "(dashed), per coil axis, at the time each was applied.");
  add("hil_tracking.svg", figure_playback_tracking(v.traces),
      "Tracking error: the reference's reading minus the field asked, per axis, over the applied sets.");
  add("hil_sensor.svg", figure_playback_sensor(v.traces),
      "The satellite's magnetometer, raw (solid), against the field asked (dashed): what the client's loop saw.");
}

}  // namespace

RenderedReport render_report(const RunView& v) {
  RenderedReport out;
  std::ostringstream h;
  const std::string name = v.run ? v.run->metadata.name : "";
  const std::string satellite = v.run ? v.run->metadata.satellite : "";
  const std::string sensor = v.run ? v.run->metadata.sensor : "";
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
    << "<meta name=\"viewport\" content=\"width=device-width\"><title>helmcal report "
    << esc(name.empty() ? v.run_dir : name) << "</title><style>\n" << report_css() << "</style></head><body>\n";
  const char* heading = v.hil && !v.calibration        ? "Hardware in the loop"
                        : v.playback && !v.calibration ? "Field playback"
                                                       : "Magnetometer calibration";
  h << "<h1>" << heading << (name.empty() ? "" : ": " + esc(name)) << "</h1>"
    << "<div class=\"sub\">" << esc(satellite.empty() ? "" : satellite + " · ")
    << esc(sensor.empty() ? "" : sensor + " · ") << esc(v.run ? v.run->started : "")
    << (v.run ? " · run " + esc(v.run->outcome) : "")
    << (v.run && v.run->simulated ? " · <strong>SIMULATED LAB (dry run)</strong>" : "")
    << " · " << esc(v.run_dir) << "</div>\n";
  h << html::verdict_section(v);

  if (v.calibration) {
    h << "<h2>Errors before and after</h2>" << html::metrics_table(*v.calibration);
    h << "<h2>Calibration constants</h2>" << html::constants_table(*v.calibration)
      << html::correlation_table(*v.calibration);
    if (const std::string methods = html::methods_section(*v.calibration); !methods.empty())
      h << "<h2>Methods compared</h2>" << methods;
  }

  h << "<h2>Figures</h2>\n";
  auto add = [&](const std::string& file, const std::string& svg, const std::string& caption) {
    out.figures.emplace_back(file, with_prolog(svg));
    h << figure_block(svg, caption + " <a href=\"figures/" + file + "\">(" + file + ")</a>");
  };
  if (v.calibration) {
    const auto& c = *v.calibration;
    if (!c.fit.history.empty()) {
      add("learning.svg", figure_learning(c.fit.history, c.before, c.field_ut, c.fit.solver),
          "Paper Fig. 2: normalised error of the uncalibrated data (δm, grey) and of the data corrected "
          "during learning (δc, blue) against the iteration.");
      add("learning_std.svg",
          figure_learning_std(c.fit.history, c.before, c.field_ut, c.noise_floor_ut, c.fit.solver),
          "Std of δ against the iteration on a log scale, with the expected noise floor.");
    } else {
      h << "<p class=\"notes\">No learning history in calibration.json: Fig. 2 is not drawn.</p>";
    }
    if (!v.points.empty()) {
      add("error_map_before.svg",
          figure_error_map(v.points, false, "fig-map-before", "Error of the uncalibrated sensor on the sphere"),
          "Paper Fig. 3: |B| − F of the raw readings at each point (circles), interpolated between them.");
      add("error_map_after.svg",
          figure_error_map(v.points, true, "fig-map-after", "Error of the calibrated sensor on the sphere"),
          "Paper Fig. 4: the same after the inverse model; note the much smaller colour scale.");
      add("residual_histogram.svg", figure_residual_histogram(v.points, c.noise_floor_ut),
          "Calibrated residual per point against the expected noise floor.");
      if (const auto worst = heading_worst_case(v.points)) {
        add("heading_error.svg", figure_heading_error(v.points),
            "Heading error per point (applied field within 60° of the sensor's x-y plane).");
        add("heading_worst_case.svg", figure_heading_worst_case(*worst),
            "Worst-case heading error, this run against the paper's " +
                format_fixed(calibration::paper::kHeadingRawDeg, 1) + "°, " +
                format_fixed(calibration::paper::kHeadingOffsetsOnlyDeg, 1) + "° and " +
                format_fixed(calibration::paper::kHeadingAllDeg, 1) + "°.");
      } else {
        h << "<p class=\"notes\">dataset.csv has no applied field (bx, by, bz): no heading figures.</p>";
      }
      add_method_figures(v, add);
    } else {
      h << "<p class=\"notes\">No per-point data (dataset.csv " << (v.dataset_present ? "unreadable" : "missing")
        << "): the error maps, histogram and heading figures are not drawn.</p>";
    }
  } else if (!v.playback && !v.hil) {
    h << "<p class=\"notes\">No calibration: no figures.</p>";
  }
  if (v.playback && !v.playback->t_s.empty()) add_playback_figures(*v.playback, add);
  if (v.hil && !v.hil->traces.t_s.empty()) add_hil_figures(*v.hil, add);
  if (!v.ambient.t_s.empty()) {
    // Under watch a point is judged by |d| against the threshold, which the figure can show; under
    // cancel by d against the d its set-point cancelled, which it does not draw.
    std::optional<double> threshold_ut;
    if (v.run && v.run->ambient && v.run->ambient->mode == "watch") threshold_ut = v.run->ambient->threshold_ut;
    add("ambient.svg", figure_ambient(v.ambient, threshold_ut),
        "The ambient change the monitor saw beside every point, d = m − K_m I − E_m (coil frame), against the time "
        "since the campaign's first point: zero at the earth_field estimate; what it is not is what the field did "
        "during the campaign (docs/ambient.md).");
  }

  // Wide tables (combine.json has many columns) scroll inside their box, not the page.
  auto section = [&](const char* title, const std::string& text) {
    h << "<h2>" << title << "</h2><div class=\"wide\">" << text << "</div>";
  };
  if (!v.sensors.empty()) section("Sensors", html::sensors_section(v));
  if (v.alignment) section("Relative alignment of the sensors", html::alignment_section(*v.alignment));
  if (v.playback) section("Field playback", html::playback_section(*v.playback));
  if (v.hil) section("Hardware in the loop", html::hil_section(*v.hil));
  if (v.earth_field) section("Earth field and coil matrix", html::earth_field_section(*v.earth_field));
  if (v.combine) section("Combining the orientations", html::combine_section(*v.combine));
  if (v.self_test) section("Sensor self-test", html::self_test_section(*v.self_test));
  section("Run", html::run_section(v));
  if (!v.notes.empty()) {
    h << "<h2>Missing or unreadable</h2><ul class=\"notes\">";
    for (const auto& n : v.notes) h << "<li>" << esc(n) << "</li>";
    h << "</ul>";
  }
  h << "</body></html>\n";
  out.html = h.str();
  return out;
}

}  // namespace helmcal::report
