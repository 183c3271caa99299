#include "report/dataset_csv.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <optional>
#include <sstream>

#include "common/csv_reader.hpp"
#include "common/error.hpp"
#include "common/durable_file.hpp"

namespace helmcal::report {

std::vector<calibration::Sample> read_dataset_csv(const std::string& path) {
  CsvReader csv = CsvReader::open(path);
  csv.read_header("naming the columns x,y,z (uT) and optionally point,bx,by,bz");
  constexpr const char* kNeedXyz = "the file needs columns x,y,z (sensor reading in uT)";
  const std::size_t xyz[3] = {csv.column("x", kNeedXyz), csv.column("y", kNeedXyz), csv.column("z", kNeedXyz)};
  const std::optional<std::size_t> bxyz[3] = {csv.find_column("bx"), csv.find_column("by"), csv.find_column("bz")};
  const int applied_columns = (bxyz[0] ? 1 : 0) + (bxyz[1] ? 1 : 0) + (bxyz[2] ? 1 : 0);
  if (applied_columns != 0 && applied_columns != 3) {
    const char* missing = !bxyz[0] ? "bx" : !bxyz[1] ? "by" : "bz";
    csv.column(missing, "the applied field needs all of bx,by,bz (uT) or none");
  }
  const auto point_col = csv.find_column("point");
  const auto overflow_col = csv.find_column("overflow");

  std::vector<calibration::Sample> samples;
  samples.reserve(csv.line_count_bound());
  while (csv.next_row()) {
    calibration::Sample s;
    s.reading_ut = calibration::Vec3(csv.number(xyz[0]), csv.number(xyz[1]), csv.number(xyz[2]));
    if (applied_columns == 3)
      s.applied_ut = calibration::Vec3(csv.number(*bxyz[0]), csv.number(*bxyz[1]), csv.number(*bxyz[2]));
    if (point_col) s.point = csv.integer(*point_col, "an integer point id");
    if (overflow_col) {
      const std::string_view v = csv.field(*overflow_col);
      if (v == "1" || v == "true" || v == "TRUE" || v == "True") {
        s.overflow = true;
      } else if (!(v == "0" || v == "false" || v == "FALSE" || v == "False" || v.empty())) {
        throw InputError(fmt::format("{}column 'overflow': '{}' must be 0 or 1; fix or remove the row", csv.where(), v));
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
