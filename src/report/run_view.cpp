#include "report/run_view.hpp"

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "calibration/preprocess.hpp"
#include "common/error.hpp"
#include "runfolder/calibration_file.hpp"
#include "runfolder/dataset_file.hpp"
#include "runfolder/file_names.hpp"
#include "runfolder/measurements_file.hpp"

namespace helmcal::report {
namespace {

namespace fs = std::filesystem;

// A JSON file of the run folder, or nothing (with a note saying why) when missing or malformed.
std::optional<nlohmann::json> load_json(const fs::path& file, bool expected, std::vector<std::string>& notes) {
  if (!fs::exists(file)) {
    if (expected) notes.push_back(file.filename().string() + " is missing");
    return std::nullopt;
  }
  std::ifstream in(file);
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    notes.push_back(file.filename().string() + " is not valid JSON (" + e.what() + ")");
    return std::nullopt;
  }
}

// One typed file of the run folder: a note when it is missing (and expected), not JSON, or not in
// the shape (or schema_version) this helmcal writes.
template <typename File>
std::optional<File> load_file(const fs::path& dir, bool expected, std::vector<std::string>& notes) {
  const std::optional<nlohmann::json> j = load_json(dir / File::kFileName, expected, notes);
  if (!j) return std::nullopt;
  try {
    return j->template get<File>();
  } catch (const nlohmann::json::exception& e) {
    notes.push_back(std::string(File::kFileName) + " has an unexpected shape (" + e.what() + ")");
  } catch (const InputError& e) {
    notes.push_back(e.what());
  }
  return std::nullopt;
}

// What of the vector campaign's residual field e the dataset's average kept (f e, combine.json's
// residual_factor of the method used for dataset.csv); zero without a combine step or e.
calibration::Vec3 residual_left_in_dataset_ut(const RunView& v) {
  if (!v.combine || !v.calibration || !v.calibration->vector ||
      !v.calibration->vector->residual_field_ut)
    return calibration::Vec3::Zero();
  for (const runfolder::CombineMethodRecord& m : v.combine->methods) {
    if (m.method == v.combine->used_for_dataset && m.residual_factor)
      return *m.residual_factor * *v.calibration->vector->residual_field_ut;
  }
  return calibration::Vec3::Zero();
}

// sensors.json, and each sensor's own files in sensors/NAME/ (a campaign of several sensors).
void load_sensor_views(const fs::path& dir, RunView& v) {
  if (fs::exists(dir / runfolder::AlignmentFile::kFileName)) {
    try {
      v.alignment = runfolder::read_alignment_file((dir / runfolder::AlignmentFile::kFileName).string());
    } catch (const std::exception& e) {
      v.notes.push_back(e.what());
    }
  }
  const std::optional<runfolder::SensorsFile> sensors = load_file<runfolder::SensorsFile>(dir, false, v.notes);
  if (!sensors) return;
  v.coil_geometry = sensors->coil_geometry;
  for (const runfolder::SensorEntry& entry : sensors->sensors) {
    SensorView s;
    s.entry = entry;
    const fs::path own = sensors->sensors.size() > 1 ? runfolder::sensor_dir(dir, entry.name) : dir;
    const fs::path calibration_file = own / runfolder::CalibrationFile::kFileName;
    if (fs::exists(calibration_file)) {
      try {
        s.calibration = runfolder::read_calibration_json(calibration_file.string());
      } catch (const std::exception& e) {
        v.notes.push_back("sensor " + entry.name + ": calibration.json is unreadable: " + e.what());
      }
    }
    s.self_test = load_file<runfolder::SelfTestFile>(own, false, v.notes);
    v.sensors.push_back(std::move(s));
  }
}

}  // namespace

RunView load_run_view(const std::string& run_dir) {
  const fs::path dir(run_dir);
  if (!fs::is_directory(dir)) {
    throw InputError(run_dir + ": not a folder; give the run folder (runs/<stamp>-<name>/) or the "
                     "output folder of 'helmcal calibrate'");
  }
  RunView v;
  v.run_dir = run_dir;
  v.run = load_file<runfolder::RunFile>(dir, true, v.notes);
  v.earth_field = load_file<runfolder::EarthFieldFile>(dir, true, v.notes);
  v.combine = load_file<runfolder::CombineFile>(dir, false, v.notes);
  v.self_test = load_file<runfolder::SelfTestFile>(dir, false, v.notes);

  v.playback = load_playback_view(run_dir);
  v.hil = load_hil_view(run_dir);
  if (const fs::path m = dir / runfolder::MeasurementsFile::kFileName; fs::exists(m)) {
    try {
      v.ambient = load_ambient_series(m.string());
    } catch (const std::exception& e) {
      v.notes.push_back(std::string("measurements.csv is unreadable, so the ambient change is not drawn: ") + e.what());
    }
  }
  // A playback or hil run makes no calibration: its absence is not worth a note there.
  const bool calibration_expected = !v.playback && !v.hil;
  const fs::path calibration_file = dir / runfolder::CalibrationFile::kFileName;
  if (fs::exists(calibration_file)) {
    try {
      v.calibration = runfolder::read_calibration_json(calibration_file.string());
    } catch (const std::exception& e) {
      v.notes.push_back(std::string("calibration.json is unreadable: ") + e.what());
    }
  } else if (calibration_expected) {
    v.notes.push_back("calibration.json is missing");
  }

  const fs::path dataset_file = dir / runfolder::DatasetFile::kFileName;
  v.dataset_present = fs::exists(dataset_file);
  if (!v.dataset_present) {
    if (calibration_expected) v.notes.push_back("dataset.csv is missing");
  } else if (v.calibration) {
    try {
      const auto samples = runfolder::read_dataset(dataset_file.string());
      // The same preprocessing as the fit (rejections, averaging per point), so the per-point
      // errors are those the metrics summarise.
      const double field_ut = v.calibration->field_ut;
      const calibration::PreparedData data = calibration::prepare(samples, field_ut, 1);
      std::vector<PointSample> points;
      for (std::size_t i = 0; i < data.raw.size(); ++i) {
        PointSample p{data.raw[i] * field_ut, std::nullopt};
        if (data.applied[i]) p.applied_ut = *data.applied[i] * field_ut;
        points.push_back(p);
      }
      v.points = compute_point_errors(v.calibration->fit.constants, field_ut, points);
      if (v.calibration->vector || v.calibration->ellipsoid)
        v.method_points = compute_method_points(*v.calibration, points, residual_left_in_dataset_ut(v));
    } catch (const std::exception& e) {
      v.notes.push_back(std::string("dataset.csv is unreadable: ") + e.what());
    }
  }
  if (v.playback) {
    for (const std::string& n : v.playback->notes) v.notes.push_back(n);
  }
  if (v.hil) {
    for (const std::string& n : v.hil->notes) v.notes.push_back(n);
  }
  load_sensor_views(dir, v);
  return v;
}

}  // namespace helmcal::report
