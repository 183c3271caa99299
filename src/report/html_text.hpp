#pragma once
// The small pieces report.html is made of: escaped text, numbers with their sigma, vectors and
// 3x3 matrices, key/value rows. Every value is escaped here, so a section renderer never writes
// file content into the page unescaped.
#include <string>
#include <string_view>

#include "calibration/earth_field.hpp"

namespace helmcal::report::html {

std::string esc(std::string_view text);
// "1.2345" with a true minus sign (U+2212) for negatives, as typeset tables have it.
std::string signed_fixed(double value, int decimals);
// value ± sigma, the sigma in grey.
std::string with_sigma(double value, double sigma, int decimals);
// "(x, y, z)" with fixed decimals.
std::string vector_text(const calibration::Vec3& v, int decimals);
// A 3x3 coil matrix as a table, rows the field axes, columns the coils.
std::string matrix_table(const calibration::Mat3& m, const std::string& caption);
// <tr><th>name</th><td>value_html</td></tr>; value_html is already HTML.
std::string kv_row(std::string_view name, const std::string& value_html);
std::string yes_no(bool value);

}  // namespace helmcal::report::html
