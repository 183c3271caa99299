#include "runfolder/hil_rows_file.hpp"

#include <fmt/format.h>

#include <cctype>
#include <cmath>
#include <limits>
#include <optional>

#include "common/csv_reader.hpp"
#include "common/error.hpp"
#include "runfolder/csv_text.hpp"

namespace helmcal::runfolder {
namespace {

using Vec3 = Eigen::Vector3d;

// Fixed decimals as playback.csv has them (times 6, fields 5, currents 6); "nan" where none.
std::string number_text(double v, int decimals) { return std::isfinite(v) ? fmt::format("{:.{}f}", v, decimals) : "nan"; }
std::string vec_text(const Vec3& v, int decimals) {
  return number_text(v(0), decimals) + "," + number_text(v(1), decimals) + "," + number_text(v(2), decimals);
}

// The client's id as one CSV field: no separator, quote or line break can come through.
std::string id_field(const std::string& id) {
  std::string out;
  for (const char c : id.substr(0, 64)) {
    const bool kept = std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.' || c == ':';
    out.push_back(kept ? c : '_');
  }
  return out;
}

struct Columns3 {
  std::size_t c[3];
  Vec3 read(const CsvReader& csv) const { return {csv.number(c[0]), csv.number(c[1]), csv.number(c[2])}; }
};

}  // namespace

std::string hil_rows_header(bool with_ambient) {
  std::string text = csv_header(HilRowsFile::kColumns);
  if (with_ambient) text += "," + csv_header(HilRowsFile::kAmbientColumns);
  return text + "\n";
}

std::string to_csv(const HilRow& r) {
  const std::string ambient = r.ambient_ut ? "," + vec_text(*r.ambient_ut, 5) : "";
  return fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}{}\n", r.client, id_field(r.id), number_text(r.client_t_s, 6),
                     number_text(r.received_t_s, 6), number_text(r.applied_t_s, 6), r.result, vec_text(r.field_ut, 5),
                     vec_text(r.set_a, 6), vec_text(r.read_a, 6), number_text(r.reference_t_s, 6),
                     vec_text(r.reference_ut, 5), number_text(r.sensor_t_s, 6), vec_text(r.sensor_ut, 5),
                     number_text(r.held_until_t_s, 6), number_text(r.written_t_s, 6), ambient);
}

HilRows read_hil_rows(const std::string& path) {
  CsvReader csv = CsvReader::open(path);
  csv.read_header("(hil.csv as `helmcal hil` writes it)");
  const auto column = [&](std::size_t i) { return csv.column(HilRowsFile::kColumns[i], "as `helmcal hil` writes it"); };
  const auto column3 = [&](std::size_t first) { return Columns3{{column(first), column(first + 1), column(first + 2)}}; };
  const std::size_t client = column(0), id = column(1), client_t = column(2), received_t = column(3),
                    applied_t = column(4), result = column(5);
  const Columns3 field = column3(6), set = column3(9), read = column3(12);
  const std::size_t reference_t = column(15);
  const Columns3 reference = column3(16);
  const std::size_t sensor_t = column(19);
  const Columns3 sensor = column3(20);
  const std::size_t held_until = column(23);
  const std::optional<std::size_t> written_t = csv.find_column(HilRowsFile::kColumns[24]);  // absent before it was added
  std::optional<Columns3> ambient;  // a session without a monitor, or a file from before it, has none
  if (csv.find_column(HilRowsFile::kAmbientColumns[0])) {
    const auto a = [&](std::size_t i) { return csv.column(HilRowsFile::kAmbientColumns[i], "as `helmcal hil` writes it"); };
    ambient = Columns3{{a(0), a(1), a(2)}};
  }
  HilRows out;
  try {
    while (csv.next_row()) {
      HilRow r;
      r.client = csv.integer(client);
      r.id = std::string(csv.field(id));
      r.client_t_s = csv.number(client_t);
      r.received_t_s = csv.number(received_t);
      r.applied_t_s = csv.number(applied_t);
      r.result = std::string(csv.field(result));
      r.field_ut = field.read(csv);
      r.set_a = set.read(csv);
      r.read_a = read.read(csv);
      r.reference_t_s = csv.number(reference_t);
      r.reference_ut = reference.read(csv);
      r.sensor_t_s = csv.number(sensor_t);
      r.sensor_ut = sensor.read(csv);
      r.held_until_t_s = csv.number(held_until);
      r.written_t_s = written_t ? csv.number(*written_t) : std::numeric_limits<double>::quiet_NaN();
      if (ambient) r.ambient_ut = ambient->read(csv);
      out.rows.push_back(std::move(r));
    }
  } catch (const InputError& e) {
    out.bad_row = e.what();
  }
  return out;
}

}  // namespace helmcal::runfolder
