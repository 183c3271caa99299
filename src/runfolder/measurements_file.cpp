#include "runfolder/measurements_file.hpp"

#include <algorithm>
#include <charconv>
#include <fstream>

#include "common/csv_reader.hpp"
#include "common/error.hpp"
#include "runfolder/csv_text.hpp"

namespace helmcal::runfolder {

namespace {
using Vec3 = Eigen::Vector3d;

// The one list of columns, in file order.
constexpr std::array<const char*, 29> kColumns{
    "orientation",        "point",        "sample",       "target_coil_x_ut",   "target_coil_y_ut",
    "target_coil_z_ut",   "target_sensor_x_ut", "target_sensor_y_ut", "target_sensor_z_ut", "set_x_a",
    "set_y_a",            "set_z_a",      "readback_x_a", "readback_y_a",       "readback_z_a",
    "raw_0",              "raw_1",        "raw_2",        "x_ut",               "y_ut",
    "z_ut",               "overflow",     "invalid",      "time",               "sensor",
    "ambient_x_ut",       "ambient_y_ut", "ambient_z_ut", "ambient_spread_ut"};
// Files and journal records written before the ambient columns, and before the sensor column.
constexpr std::size_t kColumnsBeforeAmbient = 25;
constexpr std::size_t kColumnsBeforeSensor = kColumnsBeforeAmbient - 1;
constexpr std::size_t kAmbientAt = kColumnsBeforeAmbient;

std::string column_line() { return csv_header(kColumns); }
// The first `n` column names, as a file of that older form has them.
std::string column_line_of(std::size_t n) {
  std::string all = column_line();
  std::size_t cut = 0;
  for (std::size_t i = 0; i < n; ++i) cut = all.find(',', cut) + 1;
  return all.substr(0, cut - 1);
}

void put(std::string& out, const Vec3& v) {
  for (int k = 0; k < 3; ++k) append_exact_number(out, v(k));
}

template <typename T>
bool parse_number(std::string_view s, T& out) {
  const auto r = std::from_chars(s.data(), s.data() + s.size(), out);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}
}  // namespace

std::string measurements_header(const std::vector<std::pair<std::string, std::string>>& metadata) {
  std::string h = "# helmcal measurements\n";
  for (const auto& [k, v] : metadata) h += "# " + k + ": " + v + "\n";
  h +=
      "# units: target_* uT (coil frame = commanded R b, sensor frame = b); set_*/readback_* A (coil frame);\n"
      "#   raw_0..2 counts in the order the device sent them; x_ut..z_ut sensor frame uT; time ISO-8601 UTC\n"
      "#   ambient_*_ut: the monitor's ambient change d = m - K_m I - E_m over the point, coil frame uT;\n"
      "#   ambient_spread_ut: how far d moved within the point (uT); both empty without a monitor\n"
      "# flags: overflow = an axis at the device's overflow mark; invalid = unusable sample\n";
  h += column_line();
  h += "\n";
  return h;
}

std::string to_csv(const MeasurementRow& r) {
  std::string out = r.orientation + "," + std::to_string(r.point) + "," + std::to_string(r.sample);
  put(out, r.target_coil_ut);
  put(out, r.target_sensor_ut);
  put(out, r.set_a);
  put(out, r.readback_a);
  out += "," + std::to_string(r.raw[0]) + "," + std::to_string(r.raw[1]) + "," + std::to_string(r.raw[2]);
  put(out, r.field_ut);
  out += r.overflow ? ",1" : ",0";
  out += r.invalid ? ",1" : ",0";
  out += "," + r.time + "," + r.sensor;
  if (r.ambient_ut && r.ambient_spread_ut) {
    put(out, *r.ambient_ut);
    append_exact_number(out, *r.ambient_spread_ut);
  } else {
    out += ",,,,";
  }
  out += "\n";
  return out;
}

std::string to_csv(const std::vector<MeasurementRow>& rows) {
  std::string text;
  for (const auto& r : rows) text += to_csv(r);
  return text;
}

std::optional<MeasurementRow> parse_measurement_row(std::string_view line) {
  std::vector<std::string_view> f;
  for (std::size_t start = 0;;) {
    const std::size_t comma = line.find(',', start);
    f.push_back(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  const bool known = f.size() == kColumns.size() || f.size() == kColumnsBeforeAmbient || f.size() == kColumnsBeforeSensor;
  // The sensor's name (or, in the oldest form, the time) cannot be empty: a row cut short there.
  const std::size_t last_text = std::min(f.size(), kColumnsBeforeAmbient) - 1;
  if (!known || f[last_text].empty()) return std::nullopt;
  MeasurementRow r;
  r.orientation = std::string(f[0]);
  bool ok = parse_number(f[1], r.point) && parse_number(f[2], r.sample);
  auto vec = [&](std::size_t first, Vec3& v) {
    for (int k = 0; k < 3; ++k) ok = ok && parse_number(f[first + static_cast<std::size_t>(k)], v(k));
  };
  vec(3, r.target_coil_ut);
  vec(6, r.target_sensor_ut);
  vec(9, r.set_a);
  vec(12, r.readback_a);
  for (int k = 0; k < 3; ++k) ok = ok && parse_number(f[15 + static_cast<std::size_t>(k)], r.raw[k]);
  vec(18, r.field_ut);
  ok = ok && (f[21] == "0" || f[21] == "1") && (f[22] == "0" || f[22] == "1");
  if (!ok) return std::nullopt;
  r.overflow = f[21] == "1";
  r.invalid = f[22] == "1";
  r.time = std::string(f[23]);
  if (f.size() >= kColumnsBeforeAmbient) r.sensor = std::string(f[24]);
  if (f.size() == kColumns.size()) {
    const bool none = f[kAmbientAt].empty() && f[kAmbientAt + 1].empty() && f[kAmbientAt + 2].empty() &&
                      f[kAmbientAt + 3].empty();
    if (!none) {
      Vec3 d;
      double spread = 0;
      vec(kAmbientAt, d);
      ok = ok && parse_number(f[kAmbientAt + 3], spread);
      if (!ok) return std::nullopt;
      r.ambient_ut = d;
      r.ambient_spread_ut = spread;
    }
  }
  return r;
}

MeasurementsFile::MeasurementsFile(const std::string& path, const std::string& header) : file_(path) {
  // Synced: the journal's rows can restore lost rows, not a lost header.
  if (file_.size() == 0) file_.append_synced(header);
}

std::vector<MeasurementRow> read_measurements(const std::string& path) {
  CsvReader csv = CsvReader::open(path);
  csv.read_header("(a helmcal measurements.csv): the file is damaged");
  constexpr const char* kDamaged = "this is not a helmcal measurements.csv, or it is damaged";
  std::array<std::size_t, kColumns.size()> at{};
  for (std::size_t i = 0; i < kColumnsBeforeSensor; ++i) at[i] = csv.column(kColumns[i], kDamaged);
  const std::optional<std::size_t> sensor_at = csv.find_column("sensor");
  std::optional<std::array<std::size_t, 4>> ambient_at;
  if (csv.find_column(kColumns[kAmbientAt])) {
    ambient_at = std::array<std::size_t, 4>{};
    for (std::size_t k = 0; k < 4; ++k) (*ambient_at)[k] = csv.column(kColumns[kAmbientAt + k], kDamaged);
  }

  std::vector<MeasurementRow> rows;
  while (csv.next_row()) {
    auto vec = [&](std::size_t first) {
      return Vec3(csv.number(at[first]), csv.number(at[first + 1]), csv.number(at[first + 2]));
    };
    MeasurementRow r;
    r.orientation = std::string(csv.field(at[0]));
    r.point = csv.integer(at[1]);
    r.sample = static_cast<int>(csv.integer(at[2]));
    r.target_coil_ut = vec(3);
    r.target_sensor_ut = vec(6);
    r.set_a = vec(9);
    r.readback_a = vec(12);
    for (std::size_t k = 0; k < 3; ++k) r.raw[k] = static_cast<std::int32_t>(csv.integer(at[15 + k]));
    r.field_ut = vec(18);
    r.overflow = csv.field(at[21]) == "1";
    r.invalid = csv.field(at[22]) == "1";
    r.time = std::string(csv.field(at[23]));
    if (sensor_at) r.sensor = std::string(csv.field(*sensor_at));
    if (ambient_at && !csv.field((*ambient_at)[0]).empty()) {
      const auto& a = *ambient_at;
      r.ambient_ut = Vec3(csv.number(a[0]), csv.number(a[1]), csv.number(a[2]));
      r.ambient_spread_ut = csv.number(a[3]);
    }
    rows.push_back(r);
  }
  return rows;
}

std::vector<MeasurementRow> read_measurements_so_far(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<MeasurementRow> rows;
  bool columns_seen = false;
  for (std::string line; std::getline(in, line);) {
    // A last line without its newline is a row still being written: its last column may be cut
    // short and still parse (a sensor's name, or a row of the older form without one).
    if (in.eof()) break;
    if (line.empty() || line[0] == '#') continue;
    if (!columns_seen) {
      if (line != column_line() && line != column_line_of(kColumnsBeforeAmbient) &&
          line != column_line_of(kColumnsBeforeSensor)) {
        return {};
      }
      columns_seen = true;
      continue;
    }
    if (auto r = parse_measurement_row(line)) rows.push_back(std::move(*r));
  }
  return rows;
}

}  // namespace helmcal::runfolder
