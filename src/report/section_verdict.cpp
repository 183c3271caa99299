// The verdict banner. The policy (what is accepted, what only warns) is calibration::judge_run;
// this file only shows it.
#include <sstream>

#include "calibration/acceptance.hpp"
#include "report/html_sections.hpp"
#include "report/html_text.hpp"
#include "report/svg_plot.hpp"

namespace helmcal::report::html {
namespace {

// The banner's class in report.css.
const char* css_class(calibration::RunVerdictLevel level) {
  switch (level) {
    case calibration::RunVerdictLevel::accepted: return "ok";
    case calibration::RunVerdictLevel::warning: return "warn";
    case calibration::RunVerdictLevel::rejected: return "bad";
    case calibration::RunVerdictLevel::no_calibration: return "none";
  }
  return "none";
}

// A playback run makes no calibration: its banner is the run's outcome and the playback's figures.
std::string playback_verdict(const RunView& v) {
  const PlaybackView& p = *v.playback;
  const std::string outcome = v.run ? v.run->outcome : "unknown";
  const bool done = outcome == "done";
  std::ostringstream h;
  h << "<section class=\"verdict " << (done ? "ok" : "bad") << "\" id=\"verdict\"><div class=\"verdict-title\">"
    << "PLAYBACK " << esc(outcome == "unknown" ? "OUTCOME UNKNOWN (run.json missing)" : outcome) << "</div>"
    << "<div class=\"verdict-figures\">" << p.t_s.size() << " updates · tracking rms "
    << format_fixed(p.tracking_rms_norm_ut, 4) << " µT · timing p99 " << format_fixed(p.timing_p99_ms, 2)
    << " ms, max " << format_fixed(p.timing_max_ms, 2) << " ms";
  for (const auto& c : p.checks) {
    h << " · " << esc(c.method) << " calibration |error| rms " << format_fixed(c.rms_norm_ut, 3) << " µT";
    if (c.heading) h << ", worst heading " << format_fixed(c.heading->max_deg, 2) << "°";
  }
  h << "</div>";
  if (!done && v.run && !v.run->reason.empty()) h << "<ul class=\"reasons\"><li>" << esc(v.run->reason) << "</li></ul>";
  h << "</section>\n";
  return h.str();
}

// A hil run: the Earth-field estimate's outcome (run.json) and the session's figures.
std::string hil_verdict(const RunView& v) {
  const HilView& hil = *v.hil;
  const std::string outcome = v.run ? v.run->outcome : "unknown";
  const bool done = outcome == "done" && hil.summary.has_value();
  std::ostringstream h;
  h << "<section class=\"verdict " << (done ? "ok" : "bad") << "\" id=\"verdict\"><div class=\"verdict-title\">"
    << "HARDWARE IN THE LOOP " << esc(outcome == "unknown" ? "OUTCOME UNKNOWN (run.json missing)" : outcome) << "</div>"
    << "<div class=\"verdict-figures\">" << hil.applied << " sets applied, " << hil.refused << " refused · tracking rms "
    << format_fixed(hil.traces.tracking_rms_norm_ut, 4) << " µT";
  if (hil.summary) {
    h << " · latency p99 " << format_fixed(hil.summary->latency_p99_ms, 2) << " ms · " << esc(hil.summary->ended);
  }
  h << "</div>";
  if (outcome != "done" && v.run && !v.run->reason.empty()) h << "<ul class=\"reasons\"><li>" << esc(v.run->reason) << "</li></ul>";
  h << "</section>\n";
  return h.str();
}

}  // namespace

std::string verdict_section(const RunView& v) {
  if (v.hil && !v.calibration) return hil_verdict(v);
  if (v.playback && !v.calibration) return playback_verdict(v);
  std::optional<calibration::Verdict> fit;
  if (v.calibration) fit = v.calibration->verdict;
  // A campaign of several sensors is accepted when every sensor's fit is: the banner must not say
  // ACCEPTED over a sensor whose constants would mislead the flight software. An optional sensor
  // left out is said, not judged.
  if (fit && v.sensors.size() > 1) {
    for (std::size_t i = 1; i < v.sensors.size(); ++i) {
      const SensorView& s = v.sensors[i];
      if (!s.entry.left_out.empty()) continue;
      if (!s.calibration) {
        fit->accepted = false;
        fit->reasons.push_back("sensor " + s.entry.name + ": no calibration (sensors/" + s.entry.name +
                               "/calibration.json missing)");
        continue;
      }
      if (s.calibration->verdict.accepted) continue;
      fit->accepted = false;
      for (const std::string& r : s.calibration->verdict.reasons) fit->reasons.push_back("sensor " + s.entry.name + ": " + r);
    }
  }
  const calibration::RunVerdict verdict =
      calibration::judge_run(fit, v.run ? v.run->outcome : "", v.run ? v.run->reason : "",
                             v.earth_field ? v.earth_field->checks : std::vector<calibration::Check>{});
  std::ostringstream h;
  h << "<section class=\"verdict " << css_class(verdict.level) << "\" id=\"verdict\"><div class=\"verdict-title\">"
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
    for (std::size_t i = 1; i < v.sensors.size(); ++i) {
      const SensorView& s = v.sensors[i];
      h << "<div class=\"verdict-figures\">sensor " << esc(s.entry.name) << ": ";
      if (s.calibration) {
        h << "std after " << format_fixed(s.calibration->after.std_ut, 3) << " µT (noise floor "
          << format_fixed(s.calibration->noise_floor_ut, 3) << " µT), "
          << (s.calibration->verdict.accepted ? "accepted" : "REJECTED");
      } else {
        h << (s.entry.left_out.empty() ? "no calibration" : esc(s.entry.left_out));
      }
      h << "</div>";
    }
  }
  if (!verdict.reasons.empty()) {
    h << "<ul class=\"reasons\">";
    for (const auto& r : verdict.reasons) h << "<li>" << esc(r) << "</li>";
    h << "</ul>";
  }
  h << "</section>\n";
  return h.str();
}

}  // namespace helmcal::report::html
