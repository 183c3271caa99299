#include "sequencer/measurements.hpp"

#include <cstdio>

#include "common/csv_reader.hpp"
#include "common/error.hpp"

namespace helmcal::sequencer {

namespace {
constexpr const char* kColumns =
    "orientation,point,sample,target_coil_x_ut,target_coil_y_ut,target_coil_z_ut,"
    "target_sensor_x_ut,target_sensor_y_ut,target_sensor_z_ut,set_x_a,set_y_a,set_z_a,"
    "readback_x_a,readback_y_a,readback_z_a,raw_0,raw_1,raw_2,x_ut,y_ut,z_ut,overflow,invalid,time";

void put(std::string& out, const Vec3& v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, ",%.6g,%.6g,%.6g", v(0), v(1), v(2));
  out += buf;
}
}  // namespace

std::string measurements_header(const std::vector<std::pair<std::string, std::string>>& metadata) {
  std::string h = "# helmcal measurements\n";
  for (const auto& [k, v] : metadata) h += "# " + k + ": " + v + "\n";
  h +=
      "# units: target_* uT (coil frame = commanded R b, sensor frame = b); set_*/readback_* A (coil frame);\n"
      "#   raw_0..2 counts in the order the device sent them; x_ut..z_ut sensor frame uT; time ISO-8601 UTC\n"
      "# flags: overflow = an axis at the device's overflow mark; invalid = unusable sample\n";
  h += kColumns;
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
  char buf[96];
  std::snprintf(buf, sizeof buf, ",%.9g,%.9g,%.9g", r.field_ut(0), r.field_ut(1), r.field_ut(2));
  out += buf;
  out += r.overflow ? ",1" : ",0";
  out += r.invalid ? ",1" : ",0";
  out += "," + r.time + "\n";
  return out;
}

std::string to_csv(const std::vector<MeasurementRow>& rows) {
  std::string text;
  for (const auto& r : rows) text += to_csv(r);
  return text;
}

MeasurementsFile::MeasurementsFile(const std::string& path, const std::string& header) : file_(path) {
  // Synced: the journal's rows can restore lost rows, not a lost header.
  if (file_.size() == 0) file_.append_synced(header);
}

std::vector<MeasurementRow> read_measurements(const std::string& path) {
  CsvReader csv = CsvReader::open(path);
  csv.read_header("(a helmcal measurements.csv): the file is damaged");
  constexpr const char* kDamaged = "this is not a helmcal measurements.csv, or it is damaged";
  auto col = [&](const char* name) { return csv.column(name, kDamaged); };
  auto cols3 = [&](const std::string& prefix, const std::string& suffix, const char* axes) {
    std::array<std::size_t, 3> c{};
    for (int k = 0; k < 3; ++k) c[k] = col((prefix + axes[k] + suffix).c_str());
    return c;
  };
  const std::size_t orientation = col("orientation"), point = col("point"), sample = col("sample");
  const auto target_coil = cols3("target_coil_", "_ut", "xyz");
  const auto target_sensor = cols3("target_sensor_", "_ut", "xyz");
  const auto set = cols3("set_", "_a", "xyz");
  const auto readback = cols3("readback_", "_a", "xyz");
  const auto raw = cols3("raw_", "", "012");
  const auto field = cols3("", "_ut", "xyz");
  const std::size_t overflow = col("overflow"), invalid = col("invalid"), time = col("time");

  std::vector<MeasurementRow> rows;
  while (csv.next_row()) {
    auto vec = [&](const std::array<std::size_t, 3>& c) { return Vec3(csv.number(c[0]), csv.number(c[1]), csv.number(c[2])); };
    MeasurementRow r;
    r.orientation = std::string(csv.field(orientation));
    r.point = csv.integer(point);
    r.sample = static_cast<int>(csv.integer(sample));
    r.target_coil_ut = vec(target_coil);
    r.target_sensor_ut = vec(target_sensor);
    r.set_a = vec(set);
    r.readback_a = vec(readback);
    for (int k = 0; k < 3; ++k) r.raw[k] = static_cast<std::int32_t>(csv.integer(raw[k]));
    r.field_ut = vec(field);
    r.overflow = csv.field(overflow) == "1";
    r.invalid = csv.field(invalid) == "1";
    r.time = std::string(csv.field(time));
    rows.push_back(r);
  }
  return rows;
}

}  // namespace helmcal::sequencer
