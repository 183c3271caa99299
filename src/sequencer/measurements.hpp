#pragma once
// measurements.csv: every sample of every sweep, one row each, with a '#' header carrying the
// metadata and units (as PyMeasure's results files). A point's rows are appended together, without
// a sync: the point's journal record carries them and is the point's one sync (journal.hpp);
// resume reads them back.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "hardware/units.hpp"
#include "common/durable_file.hpp"

namespace helmcal::sequencer {

using hardware::Vec3;

struct MeasurementRow {
  std::string orientation;        // "initial", "z180", ...
  long point = -1;
  int sample = 0;
  Vec3 target_coil_ut = Vec3::Zero();    // R b: commanded at the centre, coil frame
  Vec3 target_sensor_ut = Vec3::Zero();  // b: what the sensor should see
  Vec3 set_a = Vec3::Zero();             // currents commanded
  Vec3 readback_a = Vec3::Zero();        // currents the supply measured after sampling
  std::array<std::int32_t, 3> raw{0, 0, 0};
  Vec3 field_ut = Vec3::Zero();          // sensor frame, uT
  bool overflow = false;
  bool invalid = false;
  std::string time;                      // ISO-8601 UTC with milliseconds
};

// The CSV header (the '#' lines and the column names) for a new file.
std::string measurements_header(const std::vector<std::pair<std::string, std::string>>& metadata);
std::string to_csv(const MeasurementRow& row);
std::string to_csv(const std::vector<MeasurementRow>& rows);

class MeasurementsFile {
 public:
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

}  // namespace helmcal::sequencer
