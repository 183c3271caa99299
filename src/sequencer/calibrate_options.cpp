#include "sequencer/calibrate_options.hpp"

namespace helmcal::sequencer {

calibration::CalibrationOptions calibration_options(const std::optional<CalibrateStep>& c, double field_ut) {
  calibration::CalibrationOptions o;
  o.field_ut = field_ut;
  if (c) {
    o.solver = c->solver;
    o.learning_rate = c->learning_rate;
    o.max_epochs = c->max_epochs;
    o.max_iterations = c->max_iterations;
    o.seed = c->seed;
    o.huber = c->huber;
    o.huber_k = c->huber_k;
    o.noise_ut = c->noise_ut;
    o.max_cubic = c->max_cubic;
    o.scale_min = c->scale_min;
    o.scale_max = c->scale_max;
  }
  return o;
}

double sweep_field_ut(const Procedure& p) {
  for (const Step& s : p.steps) {
    if (const auto* sw = std::get_if<SweepStep>(&s.body)) return sw->field_ut;
  }
  return 60.0;
}

std::optional<CalibrateStep> calibrate_step_after(const Procedure& procedure, int index) {
  for (std::size_t i = static_cast<std::size_t>(index) + 1; i < procedure.steps.size(); ++i) {
    if (const auto* c = std::get_if<CalibrateStep>(&procedure.steps[i].body)) return *c;
  }
  return std::nullopt;
}

}  // namespace helmcal::sequencer
