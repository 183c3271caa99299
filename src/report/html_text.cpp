#include "report/html_text.hpp"

#include "report/svg_plot.hpp"

namespace helmcal::report::html {

std::string esc(std::string_view text) { return xml_escape(text); }

std::string signed_fixed(double value, int decimals) {
  const std::string text = format_fixed(value, decimals);
  return !text.empty() && text.front() == '-' ? "\u2212" + text.substr(1) : text;
}

std::string with_sigma(double value, double sigma, int decimals) {
  return format_fixed(value, decimals) + " <span class=\"sigma\">± " + format_fixed(sigma, decimals) + "</span>";
}

std::string vector_text(const calibration::Vec3& v, int decimals) {
  return "(" + format_fixed(v(0), decimals) + ", " + format_fixed(v(1), decimals) + ", " +
         format_fixed(v(2), decimals) + ")";
}

std::string matrix_table(const calibration::Mat3& m, const std::string& caption) {
  std::string h = "<table class=\"grid\"><caption>" + esc(caption) +
                  "</caption><tr><th>field \\ coil</th><th>x</th><th>y</th><th>z</th></tr>";
  const char* axes[] = {"B<sub>x</sub>", "B<sub>y</sub>", "B<sub>z</sub>"};
  for (int i = 0; i < 3; ++i) {
    h += std::string("<tr><th>") + axes[i] + "</th>";
    for (int j = 0; j < 3; ++j) h += "<td>" + format_fixed(m(i, j), 3) + "</td>";
    h += "</tr>";
  }
  return h + "</table>";
}

std::string kv_row(std::string_view name, const std::string& value_html) {
  return "<tr><th>" + esc(name) + "</th><td>" + value_html + "</td></tr>";
}

std::string yes_no(bool value) { return value ? "yes" : "no"; }

}  // namespace helmcal::report::html
