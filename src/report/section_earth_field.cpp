// earth_field.json: the estimate, the coil matrices, the verification and the checks.
#include <sstream>

#include "report/html_sections.hpp"
#include "report/html_text.hpp"
#include "report/svg_plot.hpp"

namespace helmcal::report::html {

std::string earth_field_section(const runfolder::EarthFieldFile& e) {
  std::ostringstream h;
  h << "<table class=\"kv\">"
    << kv_row("Earth field estimate (µT, coil frame)",
              vector_text(e.earth_field_ut, 3) + " ± " + vector_text(e.earth_field_sigma_ut, 3))
    << kv_row("worst verification error", format_number(e.max_verification_error_ut, 5) + " µT")
    << kv_row("coil matrix used", esc(e.matrix_used)) << "</table><div class=\"row\">"
    << matrix_table(e.coil_matrix_ut_per_a, "Coil matrix K, measured (µT/A)")
    << matrix_table(e.configured_matrix_ut_per_a, "Coil matrix, configured (µT/A)") << "</div>";
  if (!e.verification.empty()) {
    h << "<table class=\"grid\"><caption>Verification with the reference magnetometer</caption>"
      << "<tr><th>target (µT)</th><th>measured (µT)</th><th>error (µT)</th></tr>";
    for (const auto& v : e.verification) {
      h << "<tr><td>" << vector_text(v.target_ut, 3) << "</td><td>" << vector_text(v.measured_ut, 3) << "</td><td>"
        << vector_text(v.error_ut, 3) << "</td></tr>";
    }
    h << "</table>";
  }
  if (!e.checks.empty()) {
    h << "<table class=\"grid\"><caption>Checks</caption><tr><th>check</th><th>result</th><th>detail</th></tr>";
    for (const auto& c : e.checks) {
      h << "<tr><td>" << esc(c.name) << "</td><td class=\"" << (c.passed ? "pass" : "fail") << "\">"
        << (c.passed ? "passed" : "FAILED") << "</td><td>" << esc(c.detail) << "</td></tr>";
    }
    h << "</table>";
  }
  return h.str();
}

}  // namespace helmcal::report::html
