#include "runfolder/playback_rows_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/csv_reader.hpp"
#include "common/durable_file.hpp"
#include "common/error.hpp"
#include "runfolder/csv_text.hpp"

namespace helmcal::runfolder {
namespace {

using Vec3 = Eigen::Vector3d;

// A flagged sensor reading leaves its check columns non-finite: written "nan", as always.
std::string check_number_text(double v) { return std::isfinite(v) ? fmt::format("{:.5f}", v) : "nan"; }

struct PlaybackColumns3 {
  std::size_t c[3];
  Vec3 read(const CsvReader& csv) const { return {csv.number(c[0]), csv.number(c[1]), csv.number(c[2])}; }
};

// The three columns `first`..`first + 2` of kColumns (x, y, z of one quantity).
PlaybackColumns3 fixed_columns3(const CsvReader& csv, std::size_t first) {
  PlaybackColumns3 out{};
  for (std::size_t i = 0; i < 3; ++i)
    out.c[i] = csv.column(PlaybackRowsFile::kColumns[first + i], "as the playback step writes it");
  return out;
}

PlaybackColumns3 check_columns3(const CsvReader& csv, const std::string& method, std::size_t first_suffix) {
  PlaybackColumns3 out{};
  for (std::size_t i = 0; i < 3; ++i)
    out.c[i] = csv.column(method + PlaybackRowsFile::kCheckSuffixes[first_suffix + i], "as the playback step writes it");
  return out;
}

struct PlaybackRowColumns {
  std::size_t update, t_scheduled, t_actual;
  PlaybackColumns3 target, set, readback;
  std::size_t reference_t;
  PlaybackColumns3 reference;
  std::size_t sensor_t;
  PlaybackColumns3 sensor;
  std::size_t loop, profile_line;
};
using PlaybackCheckColumns = std::vector<std::pair<PlaybackColumns3, PlaybackColumns3>>;

void read_playback_row_lines(CsvReader& csv, const PlaybackRowColumns& c, const PlaybackCheckColumns& checks,
                             const std::optional<PlaybackColumns3>& ambient, std::vector<PlaybackRow>& rows) {
  while (csv.next_row()) {
    PlaybackRow r;
    r.update = csv.integer(c.update);
    r.t_scheduled_s = csv.number(c.t_scheduled);
    r.t_actual_s = csv.number(c.t_actual);
    r.target_ut = c.target.read(csv);
    r.set_a = c.set.read(csv);
    r.readback_a = c.readback.read(csv);
    r.reference_t_s = csv.number(c.reference_t);
    r.reference_ut = c.reference.read(csv);
    r.sensor_t_s = csv.number(c.sensor_t);
    r.sensor_ut = c.sensor.read(csv);
    r.loop = csv.integer(c.loop);
    r.profile_line = csv.integer(c.profile_line);
    for (const auto& [corrected, error] : checks) r.checks.push_back({corrected.read(csv), error.read(csv)});
    if (ambient) r.ambient_ut = ambient->read(csv);
    rows.push_back(std::move(r));
  }
}

}  // namespace

std::string playback_rows_header(const std::vector<std::string>& methods, bool with_ambient) {
  std::string h = csv_header(PlaybackRowsFile::kColumns);
  for (const std::string& m : methods)
    for (const char* suffix : PlaybackRowsFile::kCheckSuffixes) h += "," + m + suffix;
  if (with_ambient)
    for (const char* c : PlaybackRowsFile::kAmbientColumns) h += std::string(",") + c;
  return h + "\n";
}

std::string to_csv(const PlaybackRow& r) {
  std::string checks;
  for (const PlaybackCheckValues& c : r.checks) {
    for (int i = 0; i < 3; ++i) checks += "," + check_number_text(c.corrected_ut(i));
    for (int i = 0; i < 3; ++i) checks += "," + check_number_text(c.error_ut(i));
  }
  if (r.ambient_ut)
    for (int i = 0; i < 3; ++i) checks += fmt::format(",{:.5f}", (*r.ambient_ut)(i));
  return fmt::format(
      "{},{:.6f},{:.6f},{:.5f},{:.5f},{:.5f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.5f},{:.5f},{:.5f},"
      "{:.6f},{:.5f},{:.5f},{:.5f},{},{}{}\n",
      r.update, r.t_scheduled_s, r.t_actual_s, r.target_ut(0), r.target_ut(1), r.target_ut(2), r.set_a(0), r.set_a(1),
      r.set_a(2), r.readback_a(0), r.readback_a(1), r.readback_a(2), r.reference_t_s, r.reference_ut(0),
      r.reference_ut(1), r.reference_ut(2), r.sensor_t_s, r.sensor_ut(0), r.sensor_ut(1), r.sensor_ut(2), r.loop,
      r.profile_line, checks);
}

std::string playback_samples_header() { return csv_header(PlaybackSamplesFile::kColumns) + "\n"; }

std::string to_csv(const PlaybackSampleRow& r) {
  return fmt::format("{},{:.6f},{:.5f},{:.5f},{:.5f},{},{}\n", r.update, r.t_s, r.field_ut(0), r.field_ut(1),
                     r.field_ut(2), r.overflow ? 1 : 0, r.invalid ? 1 : 0);
}

long repair_playback_rows(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return 0;
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  const std::string s = text.str();
  const std::size_t last_newline = s.rfind('\n');
  if (last_newline == std::string::npos) {
    truncate_file(path, 0);
    return 0;
  }
  if (last_newline + 1 != s.size()) truncate_file(path, last_newline + 1);
  const long lines = static_cast<long>(std::count(s.begin(), s.begin() + static_cast<long>(last_newline) + 1, '\n'));
  return std::max(0L, lines - 1);
}

PlaybackRows read_playback_rows(const std::string& path) {
  const auto& k = PlaybackRowsFile::kColumns;
  CsvReader csv = CsvReader::open(path);
  csv.read_header("(playback.csv as the playback step writes it)");
  const auto column = [&](std::size_t i) { return csv.column(k[i], ""); };
  const PlaybackRowColumns columns{column(0),  column(1),  column(2),  fixed_columns3(csv, 3), fixed_columns3(csv, 6),
                                   fixed_columns3(csv, 9), column(12), fixed_columns3(csv, 13), column(16),
                                   fixed_columns3(csv, 17), column(20), column(21)};
  PlaybackRows out;
  PlaybackCheckColumns checks;
  for (const char* method : PlaybackRowsFile::kCheckMethods) {
    if (!csv.find_column(std::string(method) + PlaybackRowsFile::kCheckSuffixes[3])) continue;
    out.methods.emplace_back(method);
    checks.emplace_back(check_columns3(csv, method, 0), check_columns3(csv, method, 3));
  }
  std::optional<PlaybackColumns3> ambient;  // files before the monitor have none
  if (csv.find_column(PlaybackRowsFile::kAmbientColumns[0])) {
    PlaybackColumns3 a{};
    for (std::size_t i = 0; i < 3; ++i) a.c[i] = csv.column(PlaybackRowsFile::kAmbientColumns[i], "as the playback step writes it");
    ambient = a;
  }
  try {
    read_playback_row_lines(csv, columns, checks, ambient, out.rows);
  } catch (const InputError& e) {
    out.bad_row = e.what();
  }
  return out;
}

}  // namespace helmcal::runfolder
