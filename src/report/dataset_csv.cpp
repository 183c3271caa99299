#include "report/dataset_csv.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

#include "common/error.hpp"
#include "report/atomic_write.hpp"

namespace helmcal::report {

namespace {

std::string trim(std::string_view s) {
  std::size_t a = 0, b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  return std::string(s.substr(a, b - a));
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    fields.push_back(trim(std::string_view(line).substr(start, comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return fields;
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool is_comment_or_blank(const std::string& line) {
  const std::string t = trim(line);
  return t.empty() || t.front() == '#';
}

template <class T>
std::optional<T> parse(const std::string& text) {
  T value{};
  const char* end = text.data() + text.size();
  const char* begin = text.data();
  if (!text.empty() && text.front() == '+') ++begin;  // from_chars rejects a leading '+'
  auto [ptr, ec] = std::from_chars(begin, end, value);
  if (ec != std::errc() || ptr != end || text.empty()) return std::nullopt;
  return value;
}

}  // namespace

std::vector<calibration::Sample> read_dataset_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open the data file; check the path");
  std::string line;
  int line_no = 0;
  std::vector<std::string> header;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (is_comment_or_blank(line)) continue;
    header = split(line);
    break;
  }
  if (header.empty())
    throw InputError(path + ": the file is empty; expected a header row naming the columns x,y,z "
                            "(uT) and optionally point,bx,by,bz");
  const int header_line = line_no;
  std::map<std::string, std::size_t> column;
  for (std::size_t i = 0; i < header.size(); ++i) column.emplace(lower(header[i]), i);
  auto find = [&](const char* name) -> std::optional<std::size_t> {
    auto it = column.find(name);
    return it == column.end() ? std::nullopt : std::optional(it->second);
  };
  std::size_t xyz[3];
  const char* names[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    const auto c = find(names[a]);
    if (!c)
      throw InputError(path + ":" + std::to_string(header_line) + ": missing column '" + names[a] +
                       "' in the header; the file needs columns x,y,z (sensor reading in uT)");
    xyz[a] = *c;
  }
  const std::optional<std::size_t> bxyz[3] = {find("bx"), find("by"), find("bz")};
  const int applied_columns = (bxyz[0] ? 1 : 0) + (bxyz[1] ? 1 : 0) + (bxyz[2] ? 1 : 0);
  if (applied_columns != 0 && applied_columns != 3) {
    const char* missing = !bxyz[0] ? "bx" : !bxyz[1] ? "by" : "bz";
    throw InputError(path + ":" + std::to_string(header_line) + ": missing column '" + missing +
                     "': the applied field needs all of bx,by,bz (uT) or none");
  }
  const auto point_col = find("point");
  const auto overflow_col = find("overflow");

  std::vector<calibration::Sample> samples;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (is_comment_or_blank(line)) continue;
    const std::vector<std::string> f = split(line);
    const std::string where = path + ":" + std::to_string(line_no) + ": ";
    if (f.size() != header.size())
      throw InputError(where + "expected " + std::to_string(header.size()) + " fields as in the " +
                       "header, found " + std::to_string(f.size()) + "; fix or remove the row");
    auto number = [&](std::size_t col) {
      const auto v = parse<double>(f[col]);
      if (!v)
        throw InputError(where + "column '" + header[col] + "': '" + f[col] +
                         "' is not a number; fix or remove the row");
      return *v;
    };
    calibration::Sample s;
    s.reading_ut = calibration::Vec3(number(xyz[0]), number(xyz[1]), number(xyz[2]));
    if (applied_columns == 3)
      s.applied_ut = calibration::Vec3(number(*bxyz[0]), number(*bxyz[1]), number(*bxyz[2]));
    if (point_col) {
      const auto p = parse<long>(f[*point_col]);
      if (!p)
        throw InputError(where + "column 'point': '" + f[*point_col] +
                         "' is not an integer point id; fix or remove the row");
      s.point = *p;
    }
    if (overflow_col) {
      const std::string v = lower(f[*overflow_col]);
      if (v == "1" || v == "true") {
        s.overflow = true;
      } else if (!(v == "0" || v == "false" || v.empty())) {
        throw InputError(where + "column 'overflow': '" + f[*overflow_col] +
                         "' must be 0 or 1; fix or remove the row");
      }
    }
    samples.push_back(s);
  }
  if (samples.empty())
    throw InputError(path + ": the file has a header but no data rows; expected one row per "
                            "sensor reading");
  return samples;
}

void write_dataset_csv(const std::string& path, const std::vector<calibration::Sample>& samples,
                       const std::vector<std::string>& comments) {
  const bool applied = !samples.empty() && std::all_of(samples.begin(), samples.end(),
                                                       [](const auto& s) { return s.applied_ut; });
  std::ostringstream out;
  for (const std::string& c : comments) out << "# " << c << "\n";
  out << "point,x,y,z" << (applied ? ",bx,by,bz" : "") << ",overflow\n";
  char buf[64];
  auto num = [&](double v) {
    std::snprintf(buf, sizeof buf, "%.10g", v);
    return std::string(buf);
  };
  for (const auto& s : samples) {
    out << s.point << ',' << num(s.reading_ut.x()) << ',' << num(s.reading_ut.y()) << ','
        << num(s.reading_ut.z());
    if (applied)
      out << ',' << num(s.applied_ut->x()) << ',' << num(s.applied_ut->y()) << ','
          << num(s.applied_ut->z());
    out << ',' << (s.overflow ? 1 : 0) << '\n';
  }
  write_file_atomically(path, out.str());
}

}  // namespace helmcal::report
