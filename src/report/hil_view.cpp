#include "report/hil_view.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <fstream>

#include "common/error.hpp"
#include "runfolder/hil_rows_file.hpp"

namespace helmcal::report {

std::optional<HilView> load_hil_view(const std::string& run_dir) {
  namespace fs = std::filesystem;
  const fs::path dir(run_dir);
  const fs::path rows_file = dir / runfolder::HilRowsFile::kFileName;
  if (!fs::exists(rows_file)) return std::nullopt;
  HilView v;
  const fs::path json_file = dir / runfolder::HilFile::kFileName;
  if (fs::exists(json_file)) {
    try {
      std::ifstream in(json_file);
      v.summary = nlohmann::json::parse(in).get<runfolder::HilFile>();
    } catch (const std::exception& e) {
      v.notes.push_back(fmt::format("hil.json is unreadable: {}", e.what()));
    }
  } else {
    v.notes.push_back("hil.json is missing (the hil session did not end cleanly): the figures are those of hil.csv");
  }
  try {
    const runfolder::HilRows rows = runfolder::read_hil_rows(rows_file.string());
    if (!rows.bad_row.empty()) v.notes.push_back(fmt::format("hil.csv is unreadable after a point: {}", rows.bad_row));
    PlaybackView& t = v.traces;
    Vec3 sum_sq = Vec3::Zero();
    for (const runfolder::HilRow& r : rows.rows) {
      ++v.rows;
      if (r.result != runfolder::HilRowsFile::kApplied) {
        ++v.refused;
        continue;
      }
      ++v.applied;
      if (!r.reference_ut.allFinite() || !r.sensor_ut.allFinite()) continue;
      t.t_s.push_back(r.applied_t_s);
      t.target_ut.push_back(r.field_ut);
      t.commanded_ut.push_back(r.field_ut);
      t.reference_ut.push_back(r.reference_ut);
      t.sensor_ut.push_back(r.sensor_ut);
      t.lateness_ms.push_back(1000.0 * (r.applied_t_s - r.received_t_s));
      const Vec3 d = r.reference_ut - r.field_ut;
      sum_sq += d.cwiseProduct(d);
    }
    if (!t.t_s.empty()) {
      t.tracking_rms_ut = (sum_sq / static_cast<double>(t.t_s.size())).cwiseSqrt();
      t.tracking_rms_norm_ut = t.tracking_rms_ut.norm();
    }
  } catch (const InputError& e) {
    v.notes.push_back(fmt::format("hil.csv is unreadable: {}", e.what()));
  }
  return v;
}

}  // namespace helmcal::report
