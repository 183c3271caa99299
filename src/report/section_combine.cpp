// combine.json: one row per method with the figures that tell them apart.
#include <optional>
#include <sstream>

#include "report/html_sections.hpp"
#include "report/html_text.hpp"
#include "report/svg_plot.hpp"

namespace helmcal::report::html {
namespace {

std::string fixed_or_blank(const std::optional<double>& value) { return value ? format_fixed(*value, 3) : ""; }
std::string vector_or_blank(const std::optional<calibration::Vec3>& value) {
  return value ? vector_text(*value, 3) : "";
}

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + esc(n);
  return out;
}

}  // namespace

std::string combine_section(const runfolder::CombineFile& c) {
  std::ostringstream h;
  h << "<table class=\"grid\"><caption>Methods compared (the dataset uses " << esc(c.used_for_dataset)
    << ")</caption><tr><th>method</th><th>std after (µT)</th><th>p-p after (µT)</th><th>offsets (µT)</th>"
    << "<th>residual field (µT)</th><th>orientations</th><th>samples</th><th>note</th></tr>";
  for (const auto& m : c.methods) {
    h << "<tr><td>" << esc(m.method) << "</td><td>" << fixed_or_blank(m.after_std_ut) << "</td><td>"
      << fixed_or_blank(m.after_pp_ut) << "</td><td>" << vector_or_blank(m.offsets_ut) << "</td><td>"
      << vector_or_blank(m.residual_field_ut) << "</td><td>" << (m.orientations ? joined(*m.orientations) : "")
      << "</td><td>" << m.samples << "</td><td>" << (m.error ? "fit failed: " + esc(*m.error) : "")
      << "</td></tr>";
  }
  h << "</table><table class=\"kv\">" << kv_row("field", format_number(c.field_ut, 5) + " µT");
  if (c.residual_field_ut) {
    h << kv_row("residual field e (µT)",
                vector_text(*c.residual_field_ut, 3) + (c.residual_field_source ? ", from " + esc(*c.residual_field_source) : ""));
  }
  h << "</table>";
  return h.str();
}

}  // namespace helmcal::report::html
