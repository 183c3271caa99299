#include "report/playback_view.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "calibration/heading.hpp"
#include "common/csv_reader.hpp"
#include "common/percentile.hpp"
#include "common/error.hpp"
#include "runfolder/playback_rows_file.hpp"

namespace helmcal::report {
namespace {

namespace fs = std::filesystem;

Vec3 rms_of(const std::vector<Vec3>& v) {
  if (v.empty()) return Vec3::Zero();
  Vec3 sq = Vec3::Zero();
  for (const Vec3& e : v) sq += e.cwiseProduct(e);
  return (sq / static_cast<double>(v.size())).cwiseSqrt();
}

void read_rows(const fs::path& file, PlaybackView& v) {
  const runfolder::PlaybackRows rows = runfolder::read_playback_rows(file.string());
  if (!rows.bad_row.empty()) v.notes.push_back(fmt::format("playback.csv is unreadable: {}", rows.bad_row));
  struct Check {
    std::vector<Vec3> corrected_ut, applied_ut;
  };
  std::vector<Check> checks(rows.methods.size());
  for (const std::string& method : rows.methods) {
    PlaybackCheckSeries series;
    series.method = method;
    v.checks.push_back(series);
  }
  for (const runfolder::PlaybackRow& row : rows.rows) {
    const double t = row.t_actual_s;
    v.t_s.push_back(t);
    v.lateness_ms.push_back(1000.0 * (t - row.t_scheduled_s));
    v.target_ut.push_back(row.target_ut);
    v.commanded_ut.push_back(v.fixture_to_coil * v.target_ut.back());
    v.reference_ut.push_back(row.reference_ut);
    v.sensor_ut.push_back(row.sensor_ut);
    for (std::size_t m = 0; m < checks.size(); ++m) {
      const Vec3 e = row.checks[m].error_ut;
      if (!e.allFinite()) continue;  // a flagged sensor reading: nan, left out
      v.checks[m].t_s.push_back(t);
      v.checks[m].error_ut.push_back(e);
      checks[m].corrected_ut.push_back(row.checks[m].corrected_ut);
      checks[m].applied_ut.push_back(v.target_ut.back());
    }
  }
  std::vector<Vec3> tracking;
  std::vector<double> abs_ms;
  for (std::size_t i = 0; i < v.t_s.size(); ++i) {
    tracking.push_back(v.reference_ut[i] - v.commanded_ut[i]);
    abs_ms.push_back(std::abs(v.lateness_ms[i]));
  }
  v.tracking_rms_ut = rms_of(tracking);
  v.tracking_rms_norm_ut = v.tracking_rms_ut.norm();
  v.timing_p99_ms = percentile(abs_ms, 0.99);
  v.timing_max_ms = percentile(abs_ms, 1.0);
  for (std::size_t m = 0; m < checks.size(); ++m) {
    v.checks[m].rms_ut = rms_of(v.checks[m].error_ut);
    v.checks[m].rms_norm_ut = v.checks[m].rms_ut.norm();
    v.checks[m].heading = calibration::heading_error(checks[m].corrected_ut, checks[m].applied_ut);
  }
}

// The ground track, when the profile is `helmcal orbit`'s output; any other profile has none.
void read_track(const std::string& profile, PlaybackView& v) {
  if (!fs::exists(profile)) {
    v.notes.push_back(fmt::format("the profile {} is not at its path any more: no ground track", profile));
    return;
  }
  CsvReader csv = CsvReader::open(profile);
  csv.read_header("(the playback profile)");
  const auto lat = csv.find_column("lat_deg");
  const auto lon = csv.find_column("lon_deg");
  if (!lat || !lon) return;
  while (csv.next_row()) {
    v.track_lat_deg.push_back(csv.number(*lat));
    v.track_lon_deg.push_back(csv.number(*lon));
  }
}

}  // namespace

std::optional<PlaybackView> load_playback_view(const std::string& run_dir) {
  const fs::path dir(run_dir);
  const fs::path rows = dir / runfolder::PlaybackRowsFile::kFileName;
  if (!fs::exists(rows)) return std::nullopt;
  PlaybackView v;
  const fs::path json_file = dir / runfolder::PlaybackFile::kFileName;
  if (fs::exists(json_file)) {
    try {
      std::ifstream in(json_file);
      v.summary = nlohmann::json::parse(in).get<runfolder::PlaybackFile>();
      v.fixture_to_coil = v.summary->fixture_to_coil;
    } catch (const std::exception& e) {
      v.notes.push_back(fmt::format("playback.json is unreadable ({}): the fixture is taken in its initial "
                                    "orientation",
                                    e.what()));
    }
  } else {
    v.notes.push_back("playback.json is missing (the playback did not finish): the fixture is taken in its "
                      "initial orientation");
  }
  try {
    read_rows(rows, v);
  } catch (const InputError& e) {
    v.notes.push_back(fmt::format("playback.csv is unreadable: {}", e.what()));
  }
  if (v.summary) {
    try {
      read_track(v.summary->profile, v);
    } catch (const InputError& e) {
      v.notes.push_back(fmt::format("the profile is unreadable ({}): no ground track", e.what()));
    }
  }
  return v;
}

}  // namespace helmcal::report
