#pragma once
// playback.csv and playback_samples.csv: what the playback step records (docs/playback.md).
// playback.csv has one row per update, fsync'd before the next update, so a resume continues at
// the first update not on disk; playback_samples.csv every sensor sample read (appended, not
// synced: the raw stream). This file owns their columns: the sequencer writes rows through it and
// the report reads them through it.
//
// Numbers keep the fixed decimals the files have always had (times 6, fields 5, currents 6): far
// below what the instruments resolve, and the rows stay the width and text scripts know.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace helmcal::runfolder {

struct PlaybackRowsFile {
  static constexpr const char* kFileName = "playback.csv";
  // The fixed columns, in file order; a calibration check adds kCheckSuffixes per model after them.
  static constexpr std::array<const char*, 22> kColumns{
      "update",         "t_scheduled_s",  "t_actual_s",     "target_x_ut",    "target_y_ut",  "target_z_ut",
      "set_x_a",        "set_y_a",        "set_z_a",        "readback_x_a",   "readback_y_a", "readback_z_a",
      "reference_t_s",  "reference_x_ut", "reference_y_ut", "reference_z_ut", "sensor_t_s",   "sensor_x_ut",
      "sensor_y_ut",    "sensor_z_ut",    "loop",           "profile_line"};
  // <method>_x_ut ... <method>_error_z_ut: the model's corrected reading and its error against the
  // target, fixture frame.
  static constexpr std::array<const char*, 6> kCheckSuffixes{"_x_ut",       "_y_ut",       "_z_ut",
                                                             "_error_x_ut", "_error_y_ut", "_error_z_ut"};
  // The models a calibration check can have (playback::SensorModel::method).
  static constexpr std::array<const char*, 2> kCheckMethods{"scalar", "vector"};
  // With a monitor, last: the ambient change d = m - K_m I - E_m at the update, coil frame.
  static constexpr std::array<const char*, 3> kAmbientColumns{"ambient_x_ut", "ambient_y_ut", "ambient_z_ut"};
};

struct PlaybackSamplesFile {
  static constexpr const char* kFileName = "playback_samples.csv";
  static constexpr std::array<const char*, 7> kColumns{"update", "t_s", "x_ut", "y_ut", "z_ut", "overflow", "invalid"};
};

// One model's check columns of an update: nan when the sensor reading was flagged.
struct PlaybackCheckValues {
  Eigen::Vector3d corrected_ut = Eigen::Vector3d::Zero();
  Eigen::Vector3d error_ut = Eigen::Vector3d::Zero();
};

struct PlaybackRow {
  long update = 0;
  double t_scheduled_s = 0.0;
  double t_actual_s = 0.0;
  Eigen::Vector3d target_ut = Eigen::Vector3d::Zero();     // fixture frame
  Eigen::Vector3d set_a = Eigen::Vector3d::Zero();
  Eigen::Vector3d readback_a = Eigen::Vector3d::Zero();
  double reference_t_s = 0.0;
  Eigen::Vector3d reference_ut = Eigen::Vector3d::Zero();  // coil frame
  double sensor_t_s = 0.0;
  Eigen::Vector3d sensor_ut = Eigen::Vector3d::Zero();     // raw, sensor frame
  long loop = 0;
  long profile_line = 0;
  std::vector<PlaybackCheckValues> checks;                 // one per model, in header order
  std::optional<Eigen::Vector3d> ambient_ut;               // with a monitor (a header with its columns)
};

struct PlaybackSampleRow {
  long update = 0;
  double t_s = 0.0;
  Eigen::Vector3d field_ut = Eigen::Vector3d::Zero();
  bool overflow = false;
  bool invalid = false;
};

// The header line of playback.csv with the check columns of `methods` (in that order), and the
// ambient columns last when the lab has a monitor.
std::string playback_rows_header(const std::vector<std::string>& methods, bool with_ambient = false);
// One row, one line. Its checks must be as many as the header's methods, its ambient_ut set
// exactly when the header has the ambient columns.
std::string to_csv(const PlaybackRow& row);

std::string playback_samples_header();
std::string to_csv(const PlaybackSampleRow& row);

// The complete rows of playback.csv: a cut last line (a crash mid-append) is cut from the file,
// a file without one whole line is emptied. Returns the rows after the header (0 for no file).
long repair_playback_rows(const std::string& path);

struct PlaybackRows {
  std::vector<std::string> methods;  // the calibration check's models, in file order
  std::vector<PlaybackRow> rows;     // up to the first bad row
  std::string bad_row;               // what stopped the reading ("FILE:LINE: ..."), empty if none did
};
// Reads playback.csv by column name. Throws InputError for a file it cannot open or a missing
// column; a bad number or a torn row (a playback cut mid-append) ends the rows there, with
// bad_row saying so, so a report still shows every update before it.
PlaybackRows read_playback_rows(const std::string& path);

}  // namespace helmcal::runfolder
