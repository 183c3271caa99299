#pragma once
// dataset.csv of a run: the combined training set, `point,x,y,z,bx,by,bz` in uT, sensor frame
// (x..z the reading, bx..bz the applied target), as `helmcal calibrate` reads it.
#include <string>
#include <vector>

#include "calibration/combine.hpp"
#include "calibration/sample.hpp"

namespace helmcal::sequencer {

void write_dataset(const std::string& path, const std::vector<calibration::CombinedSample>& rows);
std::vector<calibration::Sample> to_samples(const std::vector<calibration::CombinedSample>& rows);

}  // namespace helmcal::sequencer
