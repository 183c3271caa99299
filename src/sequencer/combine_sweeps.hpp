#pragma once
// combine: the orientation averages of the recorded sweeps, each fitted to compare their offsets,
// and the residual field left in the data (docs/calibration.md, "Joint fit over orientations").
// Plain computation on the recorded data: on resume it simply runs again.
#include <map>
#include <vector>

#include "calibration/calibration_options.hpp"
#include "calibration/combine.hpp"
#include "calibration/sample.hpp"
#include "runfolder/combine_file.hpp"
#include "sequencer/procedure.hpp"

namespace helmcal::sequencer {

struct CombineOutcome {
  runfolder::CombineFile file;                       // combine.json
  std::vector<calibration::CombinedSample> dataset;  // the chosen average: dataset.csv
};

// Every usable reading of every sweep with its target and orientation: what the joint and the
// vector fits take.
std::vector<calibration::OrientedSample> oriented_samples(
    const std::map<Orientation, calibration::OrientationSweep>& sweeps);

// Throws JobError when the sweeps the step's `use` needs are missing.
CombineOutcome combine_sweeps(const CombineStep& step, const std::map<Orientation, calibration::OrientationSweep>& sweeps,
                              const calibration::CalibrationOptions& options);

}  // namespace helmcal::sequencer
