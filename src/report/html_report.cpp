#include "report/html_report.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <sstream>

#include "calibration/constants.hpp"
#include "common/version.hpp"
#include "report/figures.hpp"
#include "report/svg_plot.hpp"

namespace helmcal::report {
namespace {

using nlohmann::json;

std::string esc(std::string_view s) { return xml_escape(s); }

// The paper's figures for the skCUBE sensor, shown beside this run's for comparison.
constexpr double kPaperBeforePpUt = 54.279;
constexpr double kPaperBeforeStdUt = 15.342;
constexpr double kPaperAfterPpUt = 0.630;
constexpr double kPaperAfterStdUt = 0.103;

std::string text_of(const json& j) {
  if (j.is_string()) return j.get<std::string>();
  if (j.is_boolean()) return j.get<bool>() ? "yes" : "no";
  if (j.is_number_integer()) return std::to_string(j.get<long long>());
  if (j.is_number()) return format_number(j.get<double>(), 5);
  if (j.is_null()) return "";
  return j.dump();
}

std::string string_at(const std::optional<json>& j, const char* key) {
  if (!j || !j->is_object() || !j->contains(key)) return "";
  return text_of((*j)[key]);
}

// Generic rendering, for files whose exact shape belongs to another part (instruments,
// combine.json, self_test.json): objects as key/value tables, arrays of objects as tables.
std::string render_json(const json& j, int depth = 0) {
  std::ostringstream h;
  if (j.is_object()) {
    if (j.empty()) return "<em>empty</em>";
    h << "<table class=\"kv\">";
    for (const auto& [k, v] : j.items()) {
      h << "<tr><th>" << esc(k) << "</th><td>" << render_json(v, depth + 1) << "</td></tr>";
    }
    h << "</table>";
  } else if (j.is_array()) {
    const bool objects = !j.empty() && std::all_of(j.begin(), j.end(), [](const json& e) { return e.is_object(); });
    if (objects && depth < 3) {
      std::vector<std::string> keys;
      for (const auto& e : j) {
        for (const auto& [k, v] : e.items()) {
          if (std::find(keys.begin(), keys.end(), k) == keys.end()) keys.push_back(k);
        }
      }
      h << "<table class=\"grid\"><tr>";
      for (const auto& k : keys) h << "<th>" << esc(k) << "</th>";
      h << "</tr>";
      for (const auto& e : j) {
        h << "<tr>";
        for (const auto& k : keys) h << "<td>" << (e.contains(k) ? render_json(e[k], depth + 1) : "") << "</td>";
        h << "</tr>";
      }
      h << "</table>";
    } else {
      h << "[";
      for (std::size_t i = 0; i < j.size(); ++i) h << (i ? ", " : "") << render_json(j[i], depth + 1);
      h << "]";
    }
  } else {
    h << esc(text_of(j));
  }
  return h.str();
}

std::string pm(double value, double sigma, int decimals) {
  return format_fixed(value, decimals) + " <span class=\"sigma\">± " + format_fixed(sigma, decimals) + "</span>";
}

struct Verdict {
  std::string css;    // "ok", "bad", "warn", "none"
  std::string title;
  std::vector<std::string> reasons;
};

Verdict make_verdict(const RunView& v) {
  Verdict out;
  const std::string outcome = string_at(v.run, "outcome");
  const std::string run_reason = string_at(v.run, "reason");
  if (v.calibration) {
    const auto& c = *v.calibration;
    out.css = c.verdict.accepted ? "ok" : "bad";
    out.title = c.verdict.accepted ? "ACCEPTED: calibration within bounds" : "REJECTED: do not fly these constants";
    for (const auto& r : c.verdict.reasons) out.reasons.push_back(r);
  } else {
    out.css = "none";
    out.title = "NO CALIBRATION in this folder";
    out.reasons.push_back("calibration.json is missing or unreadable");
  }
  if (!outcome.empty() && outcome != "done") {
    if (out.css == "ok") {
      out.css = "warn";
      out.title = "ACCEPTED fit, but the run " + outcome;
    } else if (out.css == "none") {
      out.css = "bad";
      out.title = "RUN " + outcome + ": no calibration";
    }
    out.reasons.push_back("run " + outcome + (run_reason.empty() ? "" : ": " + run_reason));
  }
  if (v.earth_field && v.earth_field->contains("checks") && (*v.earth_field)["checks"].is_array()) {
    for (const auto& check : (*v.earth_field)["checks"]) {
      if (!check.is_object() || check.value("passed", true)) continue;
      if (out.css == "ok") {
        out.css = "warn";
        out.title = "ACCEPTED fit, but a field check failed";
      }
      out.reasons.push_back("check " + check.value("name", std::string("?")) + " failed" +
                            (check.contains("detail") ? ": " + text_of(check["detail"]) : ""));
    }
  }
  return out;
}

std::string verdict_html(const RunView& v) {
  const Verdict verdict = make_verdict(v);
  std::ostringstream h;
  h << "<section class=\"verdict " << verdict.css << "\" id=\"verdict\"><div class=\"verdict-title\">"
    << esc(verdict.title) << "</div>";
  if (v.calibration) {
    const auto& c = *v.calibration;
    h << "<div class=\"verdict-figures\">std after " << format_fixed(c.after.std_ut, 3)
      << " µT (noise floor " << format_fixed(c.noise_floor_ut, 3) << " µT, ratio "
      << format_fixed(c.residual_to_floor, 2) << ") · p-p " << format_fixed(c.before.pp_ut, 2)
      << " → " << format_fixed(c.after.pp_ut, 3) << " µT";
    if (c.heading_after) {
      h << " · worst heading error " << format_fixed(c.heading_after->max_deg, 2) << "°";
    }
    h << "</div>";
  }
  if (!verdict.reasons.empty()) {
    h << "<ul class=\"reasons\">";
    for (const auto& r : verdict.reasons) h << "<li>" << esc(r) << "</li>";
    h << "</ul>";
  }
  h << "</section>\n";
  return h.str();
}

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
  h << "<tr class=\"paper\"><th>paper, before / after</th><td>−0.4267 / −0.0060</td><td>0.4780 / 0.0045</td>"
    << "<td></td><td></td><td>" << format_fixed(kPaperBeforePpUt, 3) << " / "
    << format_fixed(kPaperAfterPpUt, 3) << "</td><td>" << format_fixed(kPaperBeforeStdUt, 3) << " / "
    << format_fixed(kPaperAfterStdUt, 3) << "</td></tr></table>\n";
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
  h << "<tr><th>X</th><td>" << pm(k.C.x(), s.C.x(), d) << "</td><td>" << pm(k.B.x(), s.B.x(), d)
    << "</td><td>" << pm(k.A.x(), s.A.x(), d) << "</td><td></td></tr>";
  h << "<tr><th>Y</th><td>" << pm(k.C.y(), s.C.y(), d) << "</td><td>" << pm(k.B.y(), s.B.y(), d)
    << "</td><td>" << pm(k.A.y(), s.A.y(), d) << "</td><td>" << pm(k.O_yx, s.O_yx, d)
    << " (O<sub>yx</sub>)</td></tr>";
  h << "<tr><th>Z</th><td>" << pm(k.C.z(), s.C.z(), d) << "</td><td>" << pm(k.B.z(), s.B.z(), d)
    << "</td><td>" << pm(k.A.z(), s.A.z(), d) << "</td><td>" << pm(k.O_zy, s.O_zy, d)
    << " (O<sub>zy</sub>)<br>" << pm(k.O_zx, s.O_zx, d) << " (O<sub>zx</sub>)</td></tr>";
  const auto p = calibration::Constants::paper_table1();
  h << "<tr class=\"paper\"><th>paper</th><td>" << format_fixed(p.C.x(), 4) << ", "
    << format_fixed(p.C.y(), 4) << ", " << format_fixed(p.C.z(), 4) << "</td><td>"
    << format_fixed(p.B.x(), 4) << ", " << format_fixed(p.B.y(), 4) << ", " << format_fixed(p.B.z(), 4)
    << "</td><td>" << format_fixed(p.A.x(), 4) << ", " << format_fixed(p.A.y(), 4) << ", "
    << format_fixed(p.A.z(), 4) << "</td><td>" << format_fixed(p.O_yx, 4) << ", "
    << format_fixed(p.O_zy, 4) << ", " << format_fixed(p.O_zx, 4) << "</td></tr></table>\n";
  h << "<table class=\"kv\"><tr><th>solver</th><td>" << esc(c.fit.solver) << ", "
    << c.fit.iterations << " iterations, " << (c.fit.converged ? "converged" : "not converged")
    << (c.fit.stop_reason.empty() ? "" : " (" + esc(c.fit.stop_reason) + ")") << "</td></tr>"
    << "<tr><th>data</th><td>" << c.points << " points from " << c.samples_used << " samples; rejected "
    << c.rejected_non_finite << " non-finite, " << c.rejected_overflow << " overflow</td></tr>"
    << "<tr><th>noise floor</th><td>" << format_fixed(c.noise_floor_ut, 3) << " µT expected; residual / floor = "
    << format_fixed(c.residual_to_floor, 2) << "</td></tr>";
  auto heading = [&](const char* name, const std::optional<calibration::HeadingStats>& hs, double paper) {
    if (!hs) return;
    h << "<tr><th>heading, " << name << "</th><td>max " << format_fixed(hs->max_deg, 2) << "°, rms "
      << format_fixed(hs->rms_deg, 2) << "° (paper max " << format_fixed(paper, 1) << "°)</td></tr>";
  };
  heading("raw", c.heading_before, kPaperHeadingRawDeg);
  heading("offsets only", c.heading_offsets_only, kPaperHeadingOffsetsDeg);
  heading("all constants", c.heading_after, kPaperHeadingAllDeg);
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

std::string vector_text(const json& j, int decimals) {
  if (!j.is_array()) return esc(text_of(j));
  std::string s = "(";
  for (std::size_t i = 0; i < j.size(); ++i) {
    s += (i ? ", " : "") + (j[i].is_number() ? format_fixed(j[i].get<double>(), decimals) : esc(text_of(j[i])));
  }
  return s + ")";
}

std::string matrix_table(const json& m, const std::string& caption) {
  if (!m.is_array()) return "";
  std::ostringstream h;
  h << "<table class=\"grid\"><caption>" << esc(caption) << "</caption><tr><th>field \\ coil</th><th>x</th><th>y</th><th>z</th></tr>";
  const char* axes[] = {"B<sub>x</sub>", "B<sub>y</sub>", "B<sub>z</sub>"};
  for (std::size_t i = 0; i < m.size() && i < 3; ++i) {
    h << "<tr><th>" << axes[i] << "</th>";
    for (std::size_t j = 0; m[i].is_array() && j < m[i].size(); ++j) {
      h << "<td>" << (m[i][j].is_number() ? format_fixed(m[i][j].get<double>(), 3) : esc(text_of(m[i][j]))) << "</td>";
    }
    h << "</tr>";
  }
  h << "</table>";
  return h.str();
}

std::string earth_field_html(const json& e) {
  std::ostringstream h;
  h << "<table class=\"kv\">";
  if (e.contains("earth_field_ut")) {
    h << "<tr><th>Earth field estimate (µT, coil frame)</th><td>" << vector_text(e["earth_field_ut"], 3);
    if (e.contains("earth_field_sigma_ut")) h << " ± " << vector_text(e["earth_field_sigma_ut"], 3);
    h << "</td></tr>";
  }
  if (e.contains("max_verification_error_ut")) {
    h << "<tr><th>worst verification error</th><td>" << esc(text_of(e["max_verification_error_ut"])) << " µT</td></tr>";
  }
  h << "</table><div class=\"row\">";
  if (e.contains("coil_matrix_ut_per_a")) h << matrix_table(e["coil_matrix_ut_per_a"], "Coil matrix K, measured (µT/A)");
  if (e.contains("configured_matrix_ut_per_a")) h << matrix_table(e["configured_matrix_ut_per_a"], "Coil matrix, configured (µT/A)");
  h << "</div>";
  if (e.contains("verification") && e["verification"].is_array() && !e["verification"].empty()) {
    h << "<table class=\"grid\"><caption>Verification with the reference magnetometer</caption>"
      << "<tr><th>target (µT)</th><th>measured (µT)</th><th>error (µT)</th></tr>";
    for (const auto& v : e["verification"]) {
      h << "<tr><td>" << vector_text(v.value("target_ut", json()), 3) << "</td><td>"
        << vector_text(v.value("measured_ut", json()), 3) << "</td><td>"
        << (v.contains("error_ut") ? (v["error_ut"].is_number() ? format_fixed(v["error_ut"].get<double>(), 3) : vector_text(v["error_ut"], 3)) : "")
        << "</td></tr>";
    }
    h << "</table>";
  }
  if (e.contains("checks") && e["checks"].is_array() && !e["checks"].empty()) {
    h << "<table class=\"grid\"><caption>Checks</caption><tr><th>check</th><th>result</th><th>detail</th></tr>";
    for (const auto& c : e["checks"]) {
      const bool passed = c.value("passed", false);
      h << "<tr><td>" << esc(c.value("name", std::string())) << "</td><td class=\""
        << (passed ? "pass" : "fail") << "\">" << (passed ? "passed" : "FAILED") << "</td><td>"
        << (c.contains("detail") ? esc(text_of(c["detail"])) : "") << "</td></tr>";
    }
    h << "</table>";
  }
  return h.str();
}

// combine.json: one row per method with the figures that tell them apart, the rest as key/value.
std::string combine_html(const json& c) {
  if (!c.is_object() || !c.contains("methods") || !c["methods"].is_array()) return render_json(c);
  std::ostringstream h;
  h << "<table class=\"grid\"><caption>Methods compared (the dataset uses "
    << esc(string_at(c, "used_for_dataset")) << ")</caption><tr><th>method</th><th>std after (µT)</th>"
    << "<th>p-p after (µT)</th><th>residual field (µT)</th><th>orientations</th><th>samples</th></tr>";
  for (const auto& m : c["methods"]) {
    if (!m.is_object()) continue;
    auto fixed = [&m](const char* key) {
      return m.contains(key) && m[key].is_number() ? format_fixed(m[key].get<double>(), 3) : std::string();
    };
    h << "<tr><td>" << esc(string_at(m, "method")) << "</td><td>" << fixed("after_std_ut") << "</td><td>"
      << fixed("after_pp_ut") << "</td><td>" << (m.contains("residual_field_ut") ? vector_text(m["residual_field_ut"], 3) : "")
      << "</td><td>" << (m.contains("orientations") ? render_json(m["orientations"]) : "") << "</td><td>"
      << esc(string_at(m, "samples")) << "</td></tr>";
  }
  h << "</table><table class=\"kv\">";
  for (const auto& [k, v] : c.items()) {
    if (k != "methods") h << "<tr><th>" << esc(k) << "</th><td>" << render_json(v) << "</td></tr>";
  }
  h << "</table>";
  return h.str();
}

std::string metadata_html(const RunView& v) {
  std::ostringstream h;
  h << "<table class=\"kv\"><tr><th>run folder</th><td>" << esc(v.run_dir) << "</td></tr>";
  if (v.run) {
    const json& r = *v.run;
    // procedure and config are {name, path, hash} objects in the sequencer's run.json.
    for (const char* key : {"procedure", "config", "started", "ended", "outcome", "reason",
                            "simulated", "resumed"}) {
      if (r.contains(key)) h << "<tr><th>" << key << "</th><td>" << render_json(r[key]) << "</td></tr>";
    }
    for (const char* key : {"software_version", "version", "software"}) {
      if (r.contains(key)) h << "<tr><th>software</th><td>" << render_json(r[key]) << "</td></tr>";
    }
    if (r.contains("metadata")) h << "<tr><th>metadata</th><td>" << render_json(r["metadata"]) << "</td></tr>";
    if (r.contains("instruments")) h << "<tr><th>instruments</th><td>" << render_json(r["instruments"]) << "</td></tr>";
  }
  h << "<tr><th>report written by</th><td>helmcal " << version() << "</td></tr></table>\n";
  return h.str();
}

std::string figure_block(const std::string& svg, const std::string& caption) {
  return "<figure>" + svg + "<figcaption>" + caption + "</figcaption></figure>\n";
}

constexpr const char* kCss = R"(
body{font-family:"DejaVu Sans",Arial,sans-serif;margin:0 auto;max-width:1220px;padding:12px 20px;color:#222;font-size:14px}
h1{font-size:22px;margin:4px 0 2px}
h2{font-size:18px;margin:22px 0 8px;border-bottom:1px solid #ccc}
.sub{color:#555;margin-bottom:10px}
.verdict{border-radius:6px;padding:12px 18px;margin:8px 0 14px;border:2px solid}
.verdict.ok{background:#e6f4ea;border-color:#1b7837}
.verdict.bad{background:#fde8e8;border-color:#b2182b}
.verdict.warn{background:#fff4e0;border-color:#e08214}
.verdict.none{background:#f0f0f0;border-color:#888}
.verdict-title{font-size:26px;font-weight:bold}
.verdict-figures{font-size:16px;margin-top:4px}
.reasons{margin:6px 0 0;font-size:15px}
table{border-collapse:collapse;margin:6px 12px 10px 0}
caption{text-align:left;font-weight:bold;padding:2px 0 4px}
.grid td,.grid th{border:1px solid #bbb;padding:3px 8px;text-align:right}
.grid th{background:#f2f2f2}
.kv th{text-align:left;padding:2px 12px 2px 0;vertical-align:top;font-weight:600}
.kv td{padding:2px 0;vertical-align:top}
.kv .kv th{font-weight:normal;color:#444}
.paper td,.paper th{color:#666;font-style:italic;font-weight:normal}
.sigma{color:#666}
.small td,.small th{font-size:11px;padding:1px 4px}
.pass{color:#1b7837}.fail{color:#b2182b;font-weight:bold}
.row{display:flex;flex-wrap:wrap;gap:8px;align-items:flex-start}
figure{margin:6px 0 14px}
figcaption{color:#444;font-size:13px;max-width:760px}
.wide{overflow-x:auto;max-width:100%}
.wide th{white-space:nowrap}
.notes{background:#fffbe6;border:1px solid #e0c060;padding:6px 12px}
)";

std::string with_prolog(const std::string& svg) {
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n" + svg;
}

}  // namespace

RenderedReport render_report(const RunView& v) {
  RenderedReport out;
  std::ostringstream h;
  const std::string name = v.run && v.run->contains("metadata") ? string_at((*v.run)["metadata"], "name") : "";
  const std::string satellite = v.run && v.run->contains("metadata") ? string_at((*v.run)["metadata"], "satellite") : "";
  const std::string sensor = v.run && v.run->contains("metadata") ? string_at((*v.run)["metadata"], "sensor") : "";
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
    << "<meta name=\"viewport\" content=\"width=device-width\"><title>helmcal report "
    << esc(name.empty() ? v.run_dir : name) << "</title><style>" << kCss << "</style></head><body>\n";
  h << "<h1>Magnetometer calibration" << (name.empty() ? "" : ": " + esc(name)) << "</h1>"
    << "<div class=\"sub\">" << esc(satellite.empty() ? "" : satellite + " · ")
    << esc(sensor.empty() ? "" : sensor + " · ") << esc(string_at(v.run, "started"))
    << (v.run ? " · run " + esc(string_at(v.run, "outcome")) : "")
    << (v.run && v.run->is_object() && v.run->value("simulated", false) ? " · <strong>SIMULATED LAB (dry run)</strong>" : "")
    << " · " << esc(v.run_dir) << "</div>\n";
  h << verdict_html(v);

  if (v.calibration) {
    h << "<h2>Errors before and after</h2>" << metrics_table(*v.calibration);
    h << "<h2>Calibration constants</h2>" << constants_table(*v.calibration) << correlation_table(*v.calibration);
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
            "Worst-case heading error, this run against the paper's 71.9°, 6.0° and 2.9°.");
      } else {
        h << "<p class=\"notes\">dataset.csv has no applied field (bx, by, bz): no heading figures.</p>";
      }
    } else {
      h << "<p class=\"notes\">No per-point data (dataset.csv " << (v.dataset_present ? "unreadable" : "missing")
        << "): the error maps, histogram and heading figures are not drawn.</p>";
    }
  } else {
    h << "<p class=\"notes\">No calibration: no figures.</p>";
  }

  // Files written by other parts may change shape: a section that cannot be read becomes a
  // note, never a failed report.
  std::vector<std::string> notes = v.notes;
  auto section = [&](const char* title, const char* file, const std::function<std::string()>& body) {
    try {
      const std::string text = body();
      // Wide tables (combine.json has many columns) scroll inside their box, not the page.
      h << "<h2>" << title << "</h2><div class=\"wide\">" << text << "</div>";
    } catch (const nlohmann::json::exception& e) {
      notes.push_back(std::string(file) + " has an unexpected shape (" + e.what() + ")");
    }
  };
  if (v.earth_field) section("Earth field and coil matrix", "earth_field.json", [&] { return earth_field_html(*v.earth_field); });
  if (v.combine) section("Combining the orientations", "combine.json", [&] { return combine_html(*v.combine); });
  if (v.self_test) section("Sensor self-test", "self_test.json", [&] { return render_json(*v.self_test); });
  section("Run", "run.json", [&] { return metadata_html(v); });
  if (!notes.empty()) {
    h << "<h2>Missing or unreadable</h2><ul class=\"notes\">";
    for (const auto& n : notes) h << "<li>" << esc(n) << "</li>";
    h << "</ul>";
  }
  h << "</body></html>\n";
  out.html = h.str();
  return out;
}

}  // namespace helmcal::report
