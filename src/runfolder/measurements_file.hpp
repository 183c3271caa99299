#pragma once
// measurements.csv: every sample of every sweep, one row each, with a '#' header carrying the
// metadata and units (as PyMeasure's results files). A point's rows are appended together, without
// a sync: the point's journal record carries them and is the point's one sync
// (sequencer/journal.hpp); resume reads them back. This file owns the columns: the sequencer
// writes rows through it and the live view and the resume read them through it.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "common/durable_file.hpp"

namespace helmcal::runfolder {

struct MeasurementRow {
  std::string orientation;        // "initial", "z180", ...
  long point = -1;
  int sample = 0;
  Eigen::Vector3d target_coil_ut = Eigen::Vector3d::Zero();    // R b: commanded at the centre, coil frame
  Eigen::Vector3d target_sensor_ut = Eigen::Vector3d::Zero();  // b: what the sensor should see
  Eigen::Vector3d set_a = Eigen::Vector3d::Zero();             // currents commanded
  Eigen::Vector3d readback_a = Eigen::Vector3d::Zero();        // currents the supply measured once settled, before sampling
  std::array<std::int32_t, 3> raw{0, 0, 0};
  Eigen::Vector3d field_ut = Eigen::Vector3d::Zero();          // sensor frame, uT
  bool overflow = false;
  bool invalid = false;
  std::string time;                      // ISO-8601 UTC with milliseconds
  // Which magnetometer (its name in the lab config; "sensor" in a one-sensor run). The last
  // column, so files written before it had one read as they were.
  std::string sensor = "sensor";
  // With a monitor: the ambient change d = m - K_m I - E_m over the point (coil frame, uT), and
  // how far d moved within it. After the sensor column, so older files read as they were; empty
  // in the file for a lab without a monitor.
  std::optional<Eigen::Vector3d> ambient_ut;
  std::optional<double> ambient_spread_ut;

  bool usable() const { return !overflow && !invalid; }
};

// The CSV header (the '#' lines and the column names) for a new file.
std::string measurements_header(const std::vector<std::pair<std::string, std::string>>& metadata);
// One row per line. Every number is written so that it reads back as the same double: a resumed
// run computes with exactly what an unbroken one had in memory.
std::string to_csv(const MeasurementRow& row);
std::string to_csv(const std::vector<MeasurementRow>& rows);

// One row as to_csv writes it (no header: a journal record's rows); nullopt for a torn or short
// line, which a reader of a file being written may meet at its end.
std::optional<MeasurementRow> parse_measurement_row(std::string_view line);

class MeasurementsFile {
 public:
  static constexpr const char* kFileName = "measurements.csv";

  // Creates the file with `header` if it does not exist or is empty; otherwise appends.
  MeasurementsFile(const std::string& path, const std::string& header);
  // Appends one point's rows (to_csv(rows)) without a sync. Returns the file size after, for
  // the journal.
  std::uint64_t append_point(std::string_view rows_csv) { return file_.append_unsynced(rows_csv); }
  // Puts every appended row on disk (after a sweep, so the file is whole without a resume).
  void sync() { file_.sync(); }
  std::uint64_t size() const { return file_.size(); }

 private:
  AppendFile file_;
};

// Reads every row back. Throws InputError naming file:line for a malformed row.
std::vector<MeasurementRow> read_measurements(const std::string& path);
// The rows of a file that may still be growing (the live view follows a run): a torn or short row
// is left out, and a file whose columns are not these gives no rows.
std::vector<MeasurementRow> read_measurements_so_far(const std::string& path);

}  // namespace helmcal::runfolder
