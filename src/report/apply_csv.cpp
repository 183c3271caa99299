#include "report/apply_csv.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <vector>

#include "calibration/inverse_model.hpp"
#include "common/error.hpp"
#include "common/version.hpp"

namespace helmcal::report {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> fields;
  for (;;) {
    const std::size_t comma = line.find(',');
    fields.push_back(trim(line.substr(0, comma)));
    if (comma == std::string_view::npos) break;
    line.remove_prefix(comma + 1);
  }
  return fields;
}

std::string number(double v) {
  if (!std::isfinite(v)) return "nan";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

}  // namespace

std::string apply_calibration_csv(const calibration::Constants& constants, double field_ut,
                                  std::istream& csv, const std::string& source_name,
                                  const std::string& calibration_name) {
  if (!(field_ut > 0.0) || !std::isfinite(field_ut)) {
    throw InputError(calibration_name + ": field_ut must be a positive number of uT (got " +
                     number(field_ut) + "); recalibrate or fix the file");
  }
  std::ostringstream out;
  std::string line;
  int line_no = 0;
  int rows = 0;
  std::size_t field_count = 0;
  std::array<std::size_t, 3> column{};
  bool have_header = false;
  auto where = [&] { return source_name + ":" + std::to_string(line_no) + ": "; };

  while (std::getline(csv, line)) {
    ++line_no;
    if (line_no == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);  // UTF-8 BOM
    const std::string_view text = trim(line);
    if (text.empty()) continue;
    if (text.front() == '#') {
      out << text << "\n";
      continue;
    }
    const auto fields = split(text);
    if (!have_header) {
      const char* names[3] = {"x", "y", "z"};
      for (int a = 0; a < 3; ++a) {
        std::size_t found = fields.size();
        for (std::size_t i = 0; i < fields.size(); ++i) {
          if (fields[i] == names[a]) found = i;
        }
        if (found == fields.size()) {
          throw InputError(where() + "no column '" + names[a] +
                           "' in the header; the CSV needs columns x, y, z (sensor readings in uT)");
        }
        column[a] = found;
      }
      for (const auto& f : fields) {
        if (f == "x_corrected" || f == "magnitude") {
          throw InputError(where() + "column '" + std::string(f) +
                           "' already present: this file looks corrected already");
        }
      }
      field_count = fields.size();
      have_header = true;
      out << "# corrected by helmcal " << version() << " apply with " << calibration_name
          << " (field " << number(field_ut) << " uT); x_corrected, y_corrected, z_corrected and "
          << "magnitude in uT\n";
      out << text << ",x_corrected,y_corrected,z_corrected,magnitude\n";
      continue;
    }
    if (fields.size() != field_count) {
      throw InputError(where() + std::to_string(fields.size()) + " fields where the header has " +
                       std::to_string(field_count) + "; fix or remove the row");
    }
    calibration::Vec3 raw;
    for (int a = 0; a < 3; ++a) {
      const std::string_view f = fields[column[a]];
      double v = 0.0;
      const auto [end, ec] = std::from_chars(f.data(), f.data() + f.size(), v);
      if (ec != std::errc() || end != f.data() + f.size() || f.empty()) {
        throw InputError(where() + "'" + std::string(f) + "' in column " + "xyz"[a] +
                         " is not a number; readings must be decimal numbers in uT");
      }
      raw[a] = v;
    }
    const calibration::Vec3 corrected = calibration::correct(constants, raw / field_ut) * field_ut;
    out << text << "," << number(corrected.x()) << "," << number(corrected.y()) << ","
        << number(corrected.z()) << "," << number(corrected.norm()) << "\n";
    ++rows;
  }
  if (csv.bad()) throw InputError(source_name + ": read error; check the file");
  if (!have_header) {
    throw InputError(source_name + ": empty file; expected a header row with x, y, z and data rows");
  }
  if (rows == 0) throw InputError(source_name + ": no data rows after the header");
  return out.str();
}

}  // namespace helmcal::report
