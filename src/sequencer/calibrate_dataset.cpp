#include "sequencer/calibrate_dataset.hpp"

#include "calibration/calibrate.hpp"
#include "calibration/ellipsoid.hpp"
#include "calibration/vector_calibration.hpp"
#include "common/error.hpp"
#include "sequencer/combine_sweeps.hpp"

namespace helmcal::sequencer {

CalibrateOutcome calibrate_dataset(const CalibrateStep& s, const std::vector<calibration::CombinedSample>& dataset,
                                   const std::map<Orientation, calibration::OrientationSweep>& sweeps,
                                   const calibration::CalibrationOptions& opts) {
  CalibrateOutcome out;
  const std::vector<calibration::Sample> samples = calibration::to_samples(dataset);
  out.report = calibration::calibrate(samples, opts);
  if (s.method == "vector" || s.method == "all") {
    // On the un-averaged sweeps: with two or more orientations the residual field e is fitted
    // jointly, with one the dataset's points are fitted as they are.
    try {
      out.report.vector = sweeps.size() >= 2 ? calibration::calibrate_vector_campaign(oriented_samples(sweeps), opts)
                                             : calibration::calibrate_vector(samples, opts);
    } catch (const InputError& e) {
      out.notes.push_back(std::string("calibrate (vector): not computed: ") + e.what());
    }
  }
  if (s.method == "all") {
    try {
      out.report.ellipsoid = calibration::calibrate_ellipsoid(samples, opts);
    } catch (const InputError& e) {
      out.notes.push_back(std::string("calibrate (ellipsoid): not computed: ") + e.what());
    }
  }
  return out;
}

std::optional<std::vector<calibration::CombinedSample>> last_sweep_dataset(
    const Procedure& procedure, int index, const std::map<Orientation, calibration::OrientationSweep>& sweeps) {
  const calibration::OrientationSweep* last = nullptr;
  for (std::size_t i = 0; i < static_cast<std::size_t>(index); ++i) {
    if (const auto* sw = std::get_if<SweepStep>(&procedure.steps[i].body)) {
      if (auto it = sweeps.find(sw->orientation); it != sweeps.end()) last = &it->second;
    }
  }
  if (!last) return std::nullopt;
  return calibration::average_orientations({*last});
}

}  // namespace helmcal::sequencer
