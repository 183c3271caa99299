#include "orbit/tle.hpp"

#include <fmt/format.h>

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "common/error.hpp"

namespace helmcal::orbit {
namespace {

struct Line {
  std::string_view text;
  int number;  // the line of the file, for messages
};

std::string trimmed(std::string_view s) {
  std::size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return std::string(s.substr(b, e - b));
}

class Reader {
 public:
  Reader(Line line, std::string_view source) : line_(line), source_(source) {}

  // Columns are 1-based and inclusive, as the format's tables print them.
  std::string_view field(int first, int last) const {
    if (static_cast<int>(line_.text.size()) < last) {
      throw error(first, last, "is missing (the line is too short)");
    }
    return line_.text.substr(first - 1, last - first + 1);
  }

  double number(int first, int last, std::string_view what) const {
    const std::string text = trimmed(field(first, last));
    char* end = nullptr;
    const double value = std::strtod(text.c_str(), &end);
    if (text.empty() || end != text.c_str() + text.size()) {
      throw error(first, last, fmt::format("({}) is '{}', not a number", what, text));
    }
    return value;
  }

  // "12345-3" = 0.12345e-3 and "-11606-4": an assumed leading decimal point and an exponent.
  double implied_decimal(int first, int last, std::string_view what) const {
    std::string text = trimmed(field(first, last));
    if (text.empty()) return 0.0;
    double sign = 1.0;
    if (text[0] == '-' || text[0] == '+') {
      sign = text[0] == '-' ? -1.0 : 1.0;
      text.erase(0, 1);
    }
    const std::size_t exp_at = text.find_last_of("+-");
    if (exp_at == std::string::npos || exp_at == 0) {
      throw error(first, last, fmt::format("({}) is '{}', not of the form 12345-6", what, text));
    }
    const std::string mantissa = "0." + text.substr(0, exp_at);
    const std::string exponent = text.substr(exp_at);
    char* end = nullptr;
    const double m = std::strtod(mantissa.c_str(), &end);
    const bool mantissa_ok = end == mantissa.c_str() + mantissa.size();
    const double e = std::strtod(exponent.c_str(), &end);
    if (!mantissa_ok || end != exponent.c_str() + exponent.size()) {
      throw error(first, last, fmt::format("({}) is '{}', not of the form 12345-6", what, text));
    }
    return sign * m * std::pow(10.0, e);
  }

  InputError error(int first, int last, std::string_view what) const {
    return InputError(fmt::format("{}:{}: TLE line {} columns {}-{} {}; fix the element set (the "
                                  "format is CelesTrak's two-line element set)",
                                  source_, line_.number, line_.text.substr(0, 1), first, last, what));
  }

  void check_checksum() const {
    if (line_.text.size() < 69) return;
    int sum = 0;
    for (char c : line_.text.substr(0, 68)) {
      if (c >= '0' && c <= '9') sum += c - '0';
      if (c == '-') sum += 1;
    }
    const char given = line_.text[68];
    if (given < '0' || given > '9' || sum % 10 != given - '0') {
      throw error(69, 69, fmt::format("(checksum) is '{}' but the line sums to {}", given, sum % 10));
    }
  }

 private:
  Line line_;
  std::string_view source_;
};

Tle parse_lines(Line l1, Line l2, std::string_view source) {
  const Reader r1(l1, source), r2(l2, source);
  if (l1.text.empty() || l1.text[0] != '1') throw r1.error(1, 1, "(line number) must be 1");
  if (l2.text.empty() || l2.text[0] != '2') throw r2.error(1, 1, "(line number) must be 2");
  r1.check_checksum();
  r2.check_checksum();

  Tle tle;
  tle.catalog_number = trimmed(r1.field(3, 7));
  if (trimmed(r2.field(3, 7)) != tle.catalog_number) {
    throw r2.error(3, 7, fmt::format("(catalog number) is not line 1's {}", tle.catalog_number));
  }
  const double two_digit_year = r1.number(19, 20, "epoch year");
  const double day_of_year = r1.number(21, 32, "epoch day of year");
  if (day_of_year < 1.0 || day_of_year >= 367.0) {
    throw r1.error(21, 32, "(epoch day of year) must be within 1-366");
  }
  // Spacetrack convention: years 57-99 are 1957-1999, 00-56 are 2000-2056.
  const int year = static_cast<int>(two_digit_year) + (two_digit_year < 57 ? 2000 : 1900);
  tle.epoch = utc_from_calendar(year, 1, 1, 0, 0, 0.0).plus_seconds((day_of_year - 1.0) * 86400.0);
  tle.bstar_per_earth_radius = r1.implied_decimal(54, 61, "B*");

  tle.inclination_deg = r2.number(9, 16, "inclination");
  tle.raan_deg = r2.number(18, 25, "right ascension of the ascending node");
  tle.eccentricity = r2.number(27, 33, "eccentricity") * 1e-7;
  tle.arg_perigee_deg = r2.number(35, 42, "argument of perigee");
  tle.mean_anomaly_deg = r2.number(44, 51, "mean anomaly");
  tle.mean_motion_rev_per_day = r2.number(53, 63, "mean motion");
  if (tle.mean_motion_rev_per_day <= 0.0) throw r2.error(53, 63, "(mean motion) must be positive");
  if (tle.eccentricity >= 1.0) throw r2.error(27, 33, "(eccentricity) must be below 1");
  return tle;
}

}  // namespace

Tle parse_tle(std::string_view line1, std::string_view line2, std::string_view source) {
  return parse_lines({line1, 1}, {line2, 2}, source);
}

Tle parse_tle_text(std::string_view text, std::string_view source) {
  std::vector<Line> lines;
  int number = 0;
  std::size_t at = 0;
  while (at <= text.size()) {
    const std::size_t end = text.find('\n', at);
    std::string_view line = text.substr(at, end == std::string_view::npos ? text.npos : end - at);
    ++number;
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.remove_suffix(1);
    if (!line.empty() && line[0] != '#') lines.push_back({line, number});
    if (end == std::string_view::npos) break;
    at = end + 1;
  }
  for (std::size_t i = 0; i + 1 < lines.size(); ++i) {
    if (lines[i].text[0] == '1' && lines[i].text.size() > 1 && lines[i].text[1] == ' ') {
      return parse_lines(lines[i], lines[i + 1], source);
    }
  }
  throw InputError(fmt::format("{}: no two-line element set found (a line starting '1 ' followed by "
                               "one starting '2 '); give a TLE file as CelesTrak publishes them",
                               source));
}

}  // namespace helmcal::orbit
