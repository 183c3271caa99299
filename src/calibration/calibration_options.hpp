#pragma once
// What the operator (or the sequencer) chooses for one calibration.
#include <cstdint>
#include <optional>
#include <string>

namespace helmcal::calibration {

struct CalibrationOptions {
  double field_ut = 60.0;          // magnitude of the applied field: the normalisation (-> 1)
  std::string solver = "lm";       // "lm" (default) or "sgd" (the paper's method)
  double learning_rate = 0.01;     // sgd: the paper's alpha
  int max_epochs = 5000;           // sgd: cap on passes over the data
  int max_iterations = 100;        // lm: cap on iterations
  std::uint64_t seed = 1;          // the random reordering of the points
  bool huber = false;              // robust weighting against outliers
  double huber_k = 1.345;          // Huber threshold in robust standard deviations (95 % efficient)
  // Acceptance bounds that a user may move (calibration/acceptance.hpp says why the defaults).
  double max_cubic = 0.05;         // |C| above it rejects the fit
  double scale_min = 0.5;          // B outside [scale_min, scale_max] rejects the fit
  double scale_max = 2.0;
  std::optional<double> noise_ut;  // per-axis sensor noise of one sample (uT); else estimated
                                   // from repeats within points, else the datasheet's 0.15
};

inline constexpr double kDatasheetNoiseUt = 0.15;  // HMC5883L datasheet, per axis

// Throws InputError naming the option when a value is out of range.
void validate(const CalibrationOptions& options);

}  // namespace helmcal::calibration
