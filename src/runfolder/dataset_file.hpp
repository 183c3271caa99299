#pragma once
// dataset.csv: the training set of a calibration. The combine step writes a run's (the combined
// samples, `point,x,y,z,bx,by,bz`), `helmcal calibrate` reads it, or any file of the same columns.
// CSV with a header row, '#' comment lines (parameters and units, as PyMeasure writes them),
// columns in any order when read:
//   x, y, z      required: sensor reading in uT, sensor frame
//   point        optional: rows sharing a point id are repeated samples of one applied field
//   bx, by, bz   optional, all three or none: the applied field in uT, sensor frame
//   overflow     optional 0/1: the sensor flagged saturation; such rows are counted and dropped
// Other columns are ignored, so a file with extra bookkeeping still loads.
#include <array>
#include <string>
#include <vector>

#include "calibration/sample.hpp"

namespace helmcal::runfolder {

struct DatasetFile {
  static constexpr const char* kFileName = "dataset.csv";
  // The columns the writer writes, in file order: bx,by,bz when every sample has an applied
  // field, overflow only when a sample overflowed (a run's combined samples never do, so a run
  // folder's file is point,x,y,z,bx,by,bz).
  static constexpr std::array<const char*, 8> kColumns{"point", "x", "y", "z", "bx", "by", "bz", "overflow"};
};

// The file's text. Each comment becomes a "# " line before the header. Every number is the
// shortest text that reads back as the same double, so calibrate fits exactly what combine had.
std::string dataset_text(const std::vector<calibration::Sample>& samples, const std::vector<std::string>& comments = {});

// Written atomically (temp file + rename). JobError if it cannot write.
void write_dataset(const std::string& path, const std::vector<calibration::Sample>& samples,
                   const std::vector<std::string>& comments = {});

// Throws InputError "FILE:LINE: what, and what to do" for a missing column (named), a bad
// number (with its text), a row of the wrong width (a torn row); "FILE: ..." for an empty or
// unreadable file.
std::vector<calibration::Sample> read_dataset(const std::string& path);

}  // namespace helmcal::runfolder
