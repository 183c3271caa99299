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

}  // namespace

std::string verdict_section(const RunView& v) {
  std::optional<calibration::Verdict> fit;
  if (v.calibration) fit = v.calibration->verdict;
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
