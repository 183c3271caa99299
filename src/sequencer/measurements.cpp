#include "sequencer/measurements.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>

#include "common/error.hpp"

namespace helmcal::sequencer {

namespace {
constexpr const char* kColumns =
    "orientation,point,sample,target_coil_x_ut,target_coil_y_ut,target_coil_z_ut,"
    "target_sensor_x_ut,target_sensor_y_ut,target_sensor_z_ut,set_x_a,set_y_a,set_z_a,"
    "readback_x_a,readback_y_a,readback_z_a,raw_0,raw_1,raw_2,x_ut,y_ut,z_ut,overflow,invalid,time";
constexpr int kColumnCount = 24;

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

MeasurementsFile::MeasurementsFile(const std::string& path, const std::string& header) : file_(path) {
  if (file_.size() == 0) file_.append(header);
}

std::uint64_t MeasurementsFile::append_point(const std::vector<MeasurementRow>& rows) {
  std::string text;
  for (const auto& r : rows) text += to_csv(r);
  return file_.append(text);
}

std::vector<MeasurementRow> read_measurements(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot read the measurements");
  std::vector<MeasurementRow> rows;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line[0] == '#' || line.rfind("orientation,", 0) == 0) continue;
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) f.push_back(cell);
    if (static_cast<int>(f.size()) != kColumnCount) {
      throw InputError(path + ":" + std::to_string(line_no) + ": expected " + std::to_string(kColumnCount) +
                       " columns, got " + std::to_string(f.size()) + ": the file is damaged");
    }
    try {
      MeasurementRow r;
      std::size_t i = 0;
      auto d = [&] { return std::stod(f[i++]); };
      auto v = [&] {
        Vec3 out;
        for (int k = 0; k < 3; ++k) out(k) = d();
        return out;
      };
      r.orientation = f[i++];
      r.point = std::stol(f[i++]);
      r.sample = std::stoi(f[i++]);
      r.target_coil_ut = v();
      r.target_sensor_ut = v();
      r.set_a = v();
      r.readback_a = v();
      for (int k = 0; k < 3; ++k) r.raw[k] = std::stoi(f[i++]);
      r.field_ut = v();
      r.overflow = f[i++] == "1";
      r.invalid = f[i++] == "1";
      r.time = f[i++];
      rows.push_back(r);
    } catch (const std::exception&) {
      throw InputError(path + ":" + std::to_string(line_no) + ": a value is not a number: the file is damaged");
    }
  }
  return rows;
}

}  // namespace helmcal::sequencer
