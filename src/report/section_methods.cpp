// The methods compared on one data set: the scalar fit, the vector fit and the ellipsoid, each
// with its residual on the points it was fitted on and on the points it had not seen (5-fold
// cross-validation), beside the figures that tell them apart. Shown only when a second method ran.
#include <cmath>
#include <optional>
#include <sstream>

#include "report/html_sections.hpp"
#include "report/html_text.hpp"
#include "report/svg_plot.hpp"

namespace helmcal::report::html {
namespace {

std::string number_or_blank(double value, int decimals) {
  return std::isfinite(value) ? format_fixed(value, decimals) : "";
}

// In-sample and held-out rms, and the ratio against its limit; a flagged fit says so.
std::string cross_validation_cells(const std::optional<calibration::CrossValidation>& cv) {
  if (!cv) return "<td></td><td></td><td></td>";
  return "<td>" + number_or_blank(cv->in_sample_rms_ut, 4) + "</td><td>" +
         number_or_blank(cv->held_out_rms_ut, 4) + "</td><td>" + number_or_blank(cv->ratio, 3) +
         " / " + number_or_blank(cv->limit_ratio, 3) +
         (cv->overfit ? " <strong>flagged</strong>" : "") + "</td>";
}

std::string row(const std::string& method, const std::string& residual,
                const std::optional<calibration::CrossValidation>& cv, double vector_rms_ut,
                double heading_max_deg, const std::string& alignment_html) {
  return "<tr><td>" + esc(method) + "</td><td>" + esc(residual) + "</td>" +
         cross_validation_cells(cv) + "<td>" + number_or_blank(vector_rms_ut, 4) + "</td><td>" +
         number_or_blank(heading_max_deg, 3) + "</td><td>" + alignment_html + "</td></tr>";
}

}  // namespace

std::string methods_section(const calibration::CalibrationReport& c) {
  if (!c.vector && !c.ellipsoid) return "";
  const double nan = std::nan("");
  std::ostringstream h;
  h << "<table class=\"grid\"><caption>Methods on this data set (held out: 5-fold "
       "cross-validation by point; the ratio is flagged above its limit)</caption><tr>"
       "<th>method</th><th>residual</th><th>in-sample rms (µT)</th><th>held-out rms (µT)</th>"
       "<th>ratio / limit</th><th>vector rms (µT)</th><th>worst heading (°)</th>"
       "<th>alignment (°)</th></tr>";
  h << row("scalar", "|B| - F", c.cross_validation, nan,
           c.heading_after ? c.heading_after->max_deg : nan, "");
  if (c.vector) {
    const auto& v = *c.vector;
    h << row("vector", "|R g(raw) - b|", v.cross_validation, v.metrics.rms_ut,
             v.metrics.heading_max_deg,
             format_fixed(v.rotation_angle_deg, 3) + ", σ " + vector_text(v.rotation_sigma_deg, 3));
  }
  if (c.ellipsoid) {
    const auto& e = *c.ellipsoid;
    h << row("ellipsoid", "|B| - F", e.cross_validation, e.metrics.rms_ut,
             e.metrics.heading_max_deg, "");
  }
  h << "</table>";
  return h.str();
}

}  // namespace helmcal::report::html
