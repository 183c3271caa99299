#include "orbit/utc_time.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <numbers>

#include "common/error.hpp"

namespace helmcal::orbit {
namespace {

constexpr double kSecondsPerDay = 86400.0;

UtcTime normalised(double whole, double fraction) {
  const double carry = std::floor(fraction);
  return {whole + carry, fraction - carry};
}

bool is_leap(int year) { return (year % 4 == 0 && year % 100 != 0) || year % 400 == 0; }

// Calendar date of a Julian date's midnight (Fliegel & Van Flandern 1968).
void calendar_of(double jd_midnight, int& year, int& month, int& day) {
  const long jdn = static_cast<long>(std::floor(jd_midnight + 0.5));
  long l = jdn + 68569;
  const long n = 4 * l / 146097;
  l = l - (146097 * n + 3) / 4;
  const long i = 4000 * (l + 1) / 1461001;
  l = l - 1461 * i / 4 + 31;
  const long j = 80 * l / 2447;
  day = static_cast<int>(l - 2447 * j / 80);
  l = j / 11;
  month = static_cast<int>(j + 2 - 12 * l);
  year = static_cast<int>(100 * (n - 49) + i + l);
}

}  // namespace

UtcTime UtcTime::plus_seconds(double seconds) const {
  const double days = seconds / kSecondsPerDay;
  const double whole_days = std::floor(days);
  return normalised(jd_whole + whole_days, jd_fraction + (days - whole_days));
}

UtcTime utc_from_calendar(int year, int month, int day, int hour, int minute, double second) {
  // Vallado's jday, exact for 1900-2100.
  const double jd = 367.0 * year - std::floor(7 * (year + std::floor((month + 9) / 12.0)) * 0.25) +
                    std::floor(275 * month / 9.0) + day + 1721013.5;
  return normalised(jd, (hour * 3600.0 + minute * 60.0 + second) / kSecondsPerDay);
}

UtcTime parse_iso_utc(std::string_view text, std::string_view what) {
  const auto bad = [&]() {
    return InputError(fmt::format("{}: '{}' is not a UTC time; write it as YYYY-MM-DDTHH:MM:SSZ, "
                                  "e.g. 2026-12-16T10:00:00Z",
                                  what, text));
  };
  const auto number = [&](std::size_t at, std::size_t len) {
    if (at + len > text.size()) throw bad();
    int value = 0;
    const auto r = std::from_chars(text.data() + at, text.data() + at + len, value);
    if (r.ec != std::errc{} || r.ptr != text.data() + at + len) throw bad();
    return value;
  };
  if (text.size() < 19 || text[4] != '-' || text[7] != '-' || (text[10] != 'T' && text[10] != ' ') ||
      text[13] != ':' || text[16] != ':') {
    throw bad();
  }
  const int year = number(0, 4), month = number(5, 2), day = number(8, 2);
  const int hour = number(11, 2), minute = number(14, 2), whole_second = number(17, 2);
  double second = whole_second;
  std::size_t at = 19;
  if (at < text.size() && text[at] == '.') {
    double scale = 0.1;
    ++at;
    const std::size_t digits_from = at;
    while (at < text.size() && text[at] >= '0' && text[at] <= '9') {
      second += (text[at] - '0') * scale;
      scale /= 10;
      ++at;
    }
    if (at == digits_from) throw bad();
  }
  if (at < text.size() && text[at] == 'Z') ++at;
  if (at != text.size()) throw bad();
  const int days_in_month[] = {31, is_leap(year) ? 29 : 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  if (year < 1900 || year > 2099 || month < 1 || month > 12 || day < 1 ||
      day > days_in_month[month - 1] || hour > 23 || minute > 59 || whole_second > 59) {
    throw bad();
  }
  return utc_from_calendar(year, month, day, hour, minute, second);
}

std::string format_iso_utc(const UtcTime& t) {
  // Round to the millisecond first, so that 59.9996 s prints as the next minute.
  const double ms_of_day = std::round(t.jd_fraction * kSecondsPerDay * 1000.0);
  const UtcTime rounded = normalised(t.jd_whole, ms_of_day / (kSecondsPerDay * 1000.0));
  int year = 0, month = 0, day = 0;
  calendar_of(rounded.jd_whole, year, month, day);
  const long ms = std::lround(rounded.jd_fraction * kSecondsPerDay * 1000.0);
  return fmt::format("{:04}-{:02}-{:02}T{:02}:{:02}:{:02}.{:03}Z", year, month, day, ms / 3600000,
                     ms / 60000 % 60, ms / 1000 % 60, ms % 1000);
}

double decimal_year(const UtcTime& t) {
  int year = 0, month = 0, day = 0;
  calendar_of(t.jd_whole, year, month, day);
  const UtcTime start = utc_from_calendar(year, 1, 1, 0, 0, 0.0);
  const double days_in_year = is_leap(year) ? 366.0 : 365.0;
  return year + days_between(start, t) / days_in_year;
}

double days_between(const UtcTime& a, const UtcTime& b) {
  return (b.jd_whole - a.jd_whole) + (b.jd_fraction - a.jd_fraction);
}

double gmst_rad(const UtcTime& t) {
  // IAU 1982 GMST (Vallado, Fundamentals of Astrodynamics, eq. 3-47), as SGP4's TEME expects.
  const double tut1 = ((t.jd_whole - 2451545.0) + t.jd_fraction) / 36525.0;
  double seconds = -6.2e-6 * tut1 * tut1 * tut1 + 0.093104 * tut1 * tut1 +
                   (876600.0 * 3600.0 + 8640184.812866) * tut1 + 67310.54841;
  constexpr double two_pi = 2.0 * std::numbers::pi;
  double angle = std::fmod(seconds * (std::numbers::pi / 180.0) / 240.0, two_pi);
  if (angle < 0.0) angle += two_pi;
  return angle;
}

}  // namespace helmcal::orbit
