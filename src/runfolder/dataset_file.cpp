#include "runfolder/dataset_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <optional>

#include "common/csv_reader.hpp"
#include "common/error.hpp"
#include "common/durable_file.hpp"
#include "runfolder/csv_text.hpp"

namespace helmcal::runfolder {

std::vector<calibration::Sample> read_dataset(const std::string& path) {
  const auto& columns = DatasetFile::kColumns;
  CsvReader csv = CsvReader::open(path);
  csv.read_header("naming the columns x,y,z (uT) and optionally point,bx,by,bz");
  constexpr const char* kNeedXyz = "the file needs columns x,y,z (sensor reading in uT)";
  const std::size_t xyz[3] = {csv.column(columns[1], kNeedXyz), csv.column(columns[2], kNeedXyz),
                              csv.column(columns[3], kNeedXyz)};
  const std::optional<std::size_t> bxyz[3] = {csv.find_column(columns[4]), csv.find_column(columns[5]),
                                              csv.find_column(columns[6])};
  const int applied_columns = (bxyz[0] ? 1 : 0) + (bxyz[1] ? 1 : 0) + (bxyz[2] ? 1 : 0);
  if (applied_columns != 0 && applied_columns != 3) {
    const char* missing = !bxyz[0] ? columns[4] : !bxyz[1] ? columns[5] : columns[6];
    csv.column(missing, "the applied field needs all of bx,by,bz (uT) or none");
  }
  const auto point_col = csv.find_column(columns[0]);
  const auto overflow_col = csv.find_column(columns[7]);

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

std::string dataset_text(const std::vector<calibration::Sample>& samples, const std::vector<std::string>& comments) {
  const bool applied = std::all_of(samples.begin(), samples.end(), [](const auto& s) { return s.applied_ut.has_value(); });
  const bool overflow = std::any_of(samples.begin(), samples.end(), [](const auto& s) { return s.overflow; });
  const auto& columns = DatasetFile::kColumns;
  std::string out;
  for (const std::string& c : comments) out += "# " + c + "\n";
  out += std::string(columns[0]) + "," + columns[1] + "," + columns[2] + "," + columns[3];
  if (applied) out += std::string(",") + columns[4] + "," + columns[5] + "," + columns[6];
  if (overflow) out += std::string(",") + columns[7];
  out += "\n";
  for (const auto& s : samples) {
    out += std::to_string(s.point);
    for (int k = 0; k < 3; ++k) append_exact_number(out, s.reading_ut(k));
    if (applied)
      for (int k = 0; k < 3; ++k) append_exact_number(out, (*s.applied_ut)(k));
    if (overflow) out += s.overflow ? ",1" : ",0";
    out += "\n";
  }
  return out;
}

void write_dataset(const std::string& path, const std::vector<calibration::Sample>& samples,
                   const std::vector<std::string>& comments) {
  write_file_atomically(path, dataset_text(samples, comments));
}

}  // namespace helmcal::runfolder
