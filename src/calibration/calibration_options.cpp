#include "calibration/calibration_options.hpp"

#include <cmath>

#include "common/error.hpp"

namespace helmcal::calibration {

void validate(const CalibrationOptions& o) {
  if (!(o.field_ut > 0.0) || !std::isfinite(o.field_ut))
    throw InputError("--field-ut must be a positive field magnitude in uT (the paper uses 60)");
  if (o.solver != "lm" && o.solver != "sgd")
    throw InputError("--solver must be 'lm' or 'sgd' (got '" + o.solver + "')");
  if (!(o.learning_rate > 0.0) || !std::isfinite(o.learning_rate))
    throw InputError("--learning-rate must be positive (the paper uses 0.01)");
  if (o.max_epochs < 1) throw InputError("--epochs must be at least 1 (the default is 5000)");
  if (o.max_iterations < 1) throw InputError("the LM iteration cap must be at least 1");
  if (!(o.huber_k > 0.0)) throw InputError("the Huber threshold must be positive (default 1.345)");
  if (!(o.max_cubic > 0.0) || !std::isfinite(o.max_cubic))
    throw InputError("--max-cubic must be a positive bound on |C| (default 0.05)");
  if (!(o.scale_min > 0.0) || !(o.scale_max > o.scale_min) || !std::isfinite(o.scale_max))
    throw InputError("--scale-min and --scale-max must be positive with scale-min < scale-max "
                     "(defaults 0.5 and 2)");
  if (o.noise_ut && (!(*o.noise_ut > 0.0) || !std::isfinite(*o.noise_ut)))
    throw InputError("--noise-ut must be a positive per-axis noise in uT (datasheet: 0.15)");
}

}  // namespace helmcal::calibration
