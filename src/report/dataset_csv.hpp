#pragma once
// The measurement file of a calibration: CSV with a header row, '#' comment lines (parameters
// and units, as PyMeasure writes them), columns in any order.
//   x, y, z      required: sensor reading in uT, sensor frame
//   point        optional: rows sharing a point id are repeated samples of one applied field
//   bx, by, bz   optional, all three or none: the applied field in uT, sensor frame
//   overflow     optional 0/1: the sensor flagged saturation; such rows are counted and dropped
// Other columns are ignored, so a file with extra bookkeeping still loads.
#include <string>
#include <vector>

#include "calibration/sample.hpp"

namespace helmcal::report {

// Throws InputError "FILE:LINE: what, and what to do" for a missing column (named), a bad
// number (with its text), a row of the wrong width; "FILE: ..." for an empty or unreadable file.
std::vector<calibration::Sample> read_dataset_csv(const std::string& path);

// Written atomically (temp file + rename). Each comment becomes a "# " line before the header.
// bx,by,bz are written when every sample has an applied field.
void write_dataset_csv(const std::string& path, const std::vector<calibration::Sample>& samples,
                       const std::vector<std::string>& comments = {});

}  // namespace helmcal::report
