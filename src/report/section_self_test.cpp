// self_test.json: the sensor's built-in self test.
#include <sstream>

#include "report/html_sections.hpp"
#include "report/html_text.hpp"
#include "report/svg_plot.hpp"

namespace helmcal::report::html {

std::string self_test_section(const runfolder::SelfTestFile& s) {
  auto counts = [](const calibration::Vec3& v) { return vector_text(v, 0); };
  std::ostringstream h;
  h << "<table class=\"kv\"><tr><th>result</th><td class=\"" << (s.passed ? "pass" : "fail") << "\">"
    << (s.passed ? "passed" : "FAILED") << "</td></tr>" << kv_row("supported", yes_no(s.supported))
    << kv_row("detail", esc(s.detail));
  if (s.positive_bias_counts) h << kv_row("positive bias (counts)", counts(*s.positive_bias_counts));
  if (s.negative_bias_counts) h << kv_row("negative bias (counts)", counts(*s.negative_bias_counts));
  h << kv_row("time", esc(s.time)) << "</table>";
  return h.str();
}

}  // namespace helmcal::report::html
