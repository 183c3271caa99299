// The fit's tables, each beside the paper's figures (calibration/paper.hpp).
#include <sstream>

#include "calibration/constants.hpp"
#include "calibration/paper.hpp"
#include "report/html_sections.hpp"
#include "report/html_text.hpp"
#include "report/svg_plot.hpp"

namespace helmcal::report::html {

namespace paper = calibration::paper;

std::string metrics_table(const calibration::CalibrationReport& c) {
  std::ostringstream h;
  auto row = [&](const std::string& name, const calibration::ErrorStats& s) {
    h << "<tr><th>" << name << "</th><td>" << format_fixed(s.delta_min, 4) << "</td><td>"
      << format_fixed(s.delta_max, 4) << "</td><td>" << format_fixed(s.delta_min * c.field_ut, 3)
      << "</td><td>" << format_fixed(s.delta_max * c.field_ut, 3) << "</td><td>"
      << format_fixed(s.pp_ut, 3) << "</td><td>" << format_fixed(s.std_ut, 3) << "</td></tr>";
  };
  h << "<table class=\"grid\"><caption>Error of the field magnitude, δ = T − 1, at F = "
    << format_fixed(c.field_ut, 1) << " µT</caption><tr><th></th><th>δ min</th><th>δ max</th>"
    << "<th>min (µT)</th><th>max (µT)</th><th>peak-to-peak (µT)</th><th>std (µT)</th></tr>";
  row("before calibration", c.before);
  row("after calibration", c.after);
  h << "<tr class=\"paper\"><th>paper, before / after</th><td>" << signed_fixed(paper::kBeforeDeltaMin, 4)
    << " / " << signed_fixed(paper::kAfterDeltaMin, 4) << "</td><td>" << signed_fixed(paper::kBeforeDeltaMax, 4)
    << " / " << signed_fixed(paper::kAfterDeltaMax, 4) << "</td><td></td><td></td><td>"
    << format_fixed(paper::kBeforePpUt, 3) << " / " << format_fixed(paper::kAfterPpUt, 3) << "</td><td>"
    << format_fixed(paper::kBeforeStdUt, 3) << " / " << format_fixed(paper::kAfterStdUt, 3)
    << "</td></tr></table>\n";
  return h.str();
}

std::string constants_table(const calibration::CalibrationReport& c) {
  const auto& k = c.fit.constants;
  const auto& s = c.fit.sigma;
  const int d = 4;
  std::ostringstream h;
  h << "<table class=\"grid\"><caption>Normalised calibration constants ± 1σ (as the paper's Table I)"
    << "</caption><tr><th>channel</th><th>C (linearity)</th><th>B (scale)</th><th>A (offset)</th>"
    << "<th>O (orthogonality)</th></tr>";
  h << "<tr><th>X</th><td>" << with_sigma(k.C.x(), s.C.x(), d) << "</td><td>" << with_sigma(k.B.x(), s.B.x(), d)
    << "</td><td>" << with_sigma(k.A.x(), s.A.x(), d) << "</td><td></td></tr>";
  h << "<tr><th>Y</th><td>" << with_sigma(k.C.y(), s.C.y(), d) << "</td><td>" << with_sigma(k.B.y(), s.B.y(), d)
    << "</td><td>" << with_sigma(k.A.y(), s.A.y(), d) << "</td><td>" << with_sigma(k.O_yx, s.O_yx, d)
    << " (O<sub>yx</sub>)</td></tr>";
  h << "<tr><th>Z</th><td>" << with_sigma(k.C.z(), s.C.z(), d) << "</td><td>" << with_sigma(k.B.z(), s.B.z(), d)
    << "</td><td>" << with_sigma(k.A.z(), s.A.z(), d) << "</td><td>" << with_sigma(k.O_zy, s.O_zy, d)
    << " (O<sub>zy</sub>)<br>" << with_sigma(k.O_zx, s.O_zx, d) << " (O<sub>zx</sub>)</td></tr>";
  const auto p = calibration::Constants::paper_table1();
  auto three = [](const calibration::Vec3& v) {
    return format_fixed(v.x(), 4) + ", " + format_fixed(v.y(), 4) + ", " + format_fixed(v.z(), 4);
  };
  h << "<tr class=\"paper\"><th>paper</th><td>" << three(p.C) << "</td><td>" << three(p.B) << "</td><td>"
    << three(p.A) << "</td><td>" << format_fixed(p.O_yx, 4) << ", " << format_fixed(p.O_zy, 4) << ", "
    << format_fixed(p.O_zx, 4) << "</td></tr></table>\n";
  h << "<table class=\"kv\"><tr><th>solver</th><td>" << esc(c.fit.solver) << ", "
    << c.fit.iterations << " iterations, " << (c.fit.converged ? "converged" : "not converged")
    << (c.fit.stop_reason.empty() ? "" : " (" + esc(c.fit.stop_reason) + ")") << "</td></tr>"
    << "<tr><th>data</th><td>" << c.points << " points from " << c.samples_used << " samples; rejected "
    << c.rejected_non_finite << " non-finite, " << c.rejected_overflow << " overflow</td></tr>"
    << "<tr><th>noise floor</th><td>" << format_fixed(c.noise_floor_ut, 3) << " µT expected; residual / floor = "
    << format_fixed(c.residual_to_floor, 2) << "</td></tr>";
  auto heading = [&](const char* name, const std::optional<calibration::HeadingStats>& hs, double paper_deg) {
    if (!hs) return;
    h << "<tr><th>heading, " << name << "</th><td>max " << format_fixed(hs->max_deg, 2) << "°, rms "
      << format_fixed(hs->rms_deg, 2) << "° (paper max " << format_fixed(paper_deg, 1) << "°)</td></tr>";
  };
  heading("raw", c.heading_before, paper::kHeadingRawDeg);
  heading("offsets only", c.heading_offsets_only, paper::kHeadingOffsetsOnlyDeg);
  heading("all constants", c.heading_after, paper::kHeadingAllDeg);
  h << "</table>\n";
  return h.str();
}

std::string correlation_table(const calibration::CalibrationReport& c) {
  if (c.fit.correlation.isZero(0.0)) return "";
  std::ostringstream h;
  h << "<details><summary>Correlation of the constants</summary><table class=\"grid small\"><tr><th></th>";
  for (int i = 0; i < calibration::kParameterCount; ++i) h << "<th>" << calibration::parameter_name(i) << "</th>";
  h << "</tr>";
  for (int i = 0; i < calibration::kParameterCount; ++i) {
    h << "<tr><th>" << calibration::parameter_name(i) << "</th>";
    for (int j = 0; j < calibration::kParameterCount; ++j) {
      const double r = c.fit.correlation(i, j);
      h << "<td style=\"background:" << diverging_colour(0.5 + 0.5 * r).hex() << "\">"
        << format_fixed(r, 2) << "</td>";
    }
    h << "</tr>";
  }
  h << "</table></details>\n";
  return h.str();
}

}  // namespace helmcal::report::html
