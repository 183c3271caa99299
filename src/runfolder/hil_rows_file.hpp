#pragma once
// hil.csv: every set a `helmcal hil` client sent (docs/hil.md), one row each, appended and
// fsync'd as it is decided: when it came, what was applied and when (or why nothing was), the
// currents set and read back, and the reference's and the sensor's last samples while the field
// was held (before the next set, or the client's end), so the row says what the cage made of it.
// This file owns its columns: `helmcal hil` writes rows through it and the report reads them.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace helmcal::runfolder {

struct HilRowsFile {
  static constexpr const char* kFileName = "hil.csv";
  static constexpr std::array<const char*, 25> kColumns{
      "client",        "id",           "client_t_s",     "received_t_s",   "applied_t_s",    "result",
      "field_x_ut",    "field_y_ut",   "field_z_ut",     "set_x_a",        "set_y_a",        "set_z_a",
      "read_x_a",      "read_y_a",     "read_z_a",       "reference_t_s",  "reference_x_ut", "reference_y_ut",
      "reference_z_ut", "sensor_t_s",  "sensor_x_ut",    "sensor_y_ut",    "sensor_z_ut",    "held_until_t_s",
      "written_t_s"};
  // With a monitor, last: the filtered ambient change d when the set was decided, coil frame
  // (docs/hil.md); files of a session without one, and those written before it, have none.
  static constexpr std::array<const char*, 3> kAmbientColumns{"ambient_x_ut", "ambient_y_ut", "ambient_z_ut"};
  // "applied", or the error code of the refusal (sequencer/hil_protocol.hpp).
  static constexpr const char* kApplied = "applied";
};

// Times in s on the run's clock (from the start of serving); NaN ("nan") where there is no value:
// a refused set applies nothing, a field held shorter than the reference's period has no sample.
struct HilRow {
  long client = 0;
  std::string id;                 // the client's; letters, digits and -_.:, else replaced by '_'
  double client_t_s = 0.0;
  double received_t_s = 0.0;
  double applied_t_s = 0.0;
  std::string result;             // kApplied or the refusal's code
  Eigen::Vector3d field_ut = Eigen::Vector3d::Zero();      // asked, fixture frame
  Eigen::Vector3d set_a = Eigen::Vector3d::Zero();
  Eigen::Vector3d read_a = Eigen::Vector3d::Zero();
  double reference_t_s = 0.0;
  Eigen::Vector3d reference_ut = Eigen::Vector3d::Zero();  // coil frame
  double sensor_t_s = 0.0;
  Eigen::Vector3d sensor_ut = Eigen::Vector3d::Zero();     // raw, sensor frame
  double held_until_t_s = 0.0;    // the next set came, or the client ended
  // The supply's last setpoint write answered, before the read of its statuses that applied_t_s
  // ends with; NaN for a set that waited for the coils to settle (a connection's first, a polarity
  // reversal), for a refused one, and in a file written before this column.
  double written_t_s = 0.0;
  // With a monitor (a header with its columns): d when the set was decided, what `ambient: cancel`
  // took out of it; NaN before the monitor's first usable sample.
  std::optional<Eigen::Vector3d> ambient_ut;
};

// The ambient columns last when the session has a monitor.
std::string hil_rows_header(bool with_ambient = false);
// One row, one line; its ambient_ut set exactly when the header has the ambient columns.
std::string to_csv(const HilRow& row);

struct HilRows {
  std::vector<HilRow> rows;  // up to the first bad row
  std::string bad_row;       // what stopped the reading ("FILE:LINE: ..."), empty if none did
};
// Reads hil.csv by column name. Throws InputError for a file it cannot open or a missing column; a
// bad number or a torn row ends the rows there, with bad_row saying so.
HilRows read_hil_rows(const std::string& path);

}  // namespace helmcal::runfolder
