#include "report/apply_csv.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <iterator>
#include <sstream>

#include "calibration/inverse_model.hpp"
#include "common/csv_reader.hpp"
#include "common/error.hpp"
#include "common/version.hpp"

namespace helmcal::report {
namespace {

std::string number(double v) {
  if (!std::isfinite(v)) return "nan";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

}  // namespace

std::string apply_calibration_csv(const calibration::Constants& constants, double field_ut,
                                  std::istream& in, const std::string& source_name,
                                  const std::string& calibration_name,
                                  const Eigen::Matrix3d* rotation) {
  if (!(field_ut > 0.0) || !std::isfinite(field_ut)) {
    throw InputError(calibration_name + ": field_ut must be a positive number of uT (got " +
                     number(field_ut) + "); recalibrate or fix the file");
  }
  std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (in.bad()) throw InputError(source_name + ": read error; check the file");
  CsvReader csv(std::move(text), source_name);
  std::ostringstream out;
  csv.on_comment([&](std::string_view comment) { out << comment << "\n"; });  // kept in the output
  csv.read_header("with x, y, z (uT) and data rows");
  constexpr const char* kNeedXyz = "the CSV needs columns x, y, z (sensor readings in uT)";
  const std::size_t column[3] = {csv.column("x", kNeedXyz), csv.column("y", kNeedXyz), csv.column("z", kNeedXyz)};
  for (const char* added : {"x_corrected", "magnitude"}) {
    if (csv.find_column(added)) {
      throw InputError(fmt::format("{}:{}: column '{}' already present: this file looks corrected already",
                                   source_name, csv.header_line(), added));
    }
  }
  out << "# corrected by helmcal " << version() << " apply with " << calibration_name << " (field "
      << number(field_ut) << " uT"
      << (rotation ? ", vector method: fixture frame" : "")
      << "); x_corrected, y_corrected, z_corrected and magnitude in uT\n";
  out << csv.header_text() << ",x_corrected,y_corrected,z_corrected,magnitude\n";

  int rows = 0;
  while (csv.next_row()) {
    const calibration::Vec3 raw(csv.number(column[0]), csv.number(column[1]), csv.number(column[2]));
    calibration::Vec3 corrected = calibration::correct(constants, raw / field_ut) * field_ut;
    if (rotation) corrected = *rotation * corrected;
    out << csv.row_text() << "," << number(corrected.x()) << "," << number(corrected.y()) << ","
        << number(corrected.z()) << "," << number(corrected.norm()) << "\n";
    ++rows;
  }
  if (rows == 0) throw InputError(source_name + ": no data rows after the header");
  return out.str();
}

}  // namespace helmcal::report
