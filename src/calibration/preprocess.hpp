#pragma once
// The paper's preprocessing: drop unusable rows (counted), normalise by the field magnitude,
// average the repeated samples of a point, and reorder the points at random (seeded).
#include <cstdint>
#include <optional>
#include <vector>

#include "calibration/sample.hpp"

namespace helmcal::calibration {

struct PreparedData {
  std::vector<Vec3> raw;                      // normalised (reading / field_ut), one per point
  std::vector<std::optional<Vec3>> applied;   // normalised applied field, same order
  std::vector<int> samples_per_point;         // how many rows each point averages
  int rows_used = 0;
  int rejected_non_finite = 0;
  int rejected_overflow = 0;
  // Per-axis sensor noise (uT, one sample) pooled from the scatter of repeated samples within
  // points, and its degrees of freedom; empty when no point has repeats.
  std::optional<double> repeat_noise_ut;
  int repeat_noise_dof = 0;
  // Per-axis noise (uT, one sample) of a stream: the rows in their recorded order, when the
  // reading moves little from row to row (stream_noise.hpp). Empty otherwise.
  std::optional<Vec3> stream_noise_ut;
};

// The repeats give the noise when they have at least this many degrees of freedom (then good to
// about 13 %).
inline constexpr int kMinRepeatNoiseDof = 30;

// field_ut must be > 0. Points keep their first-appearance order, then are shuffled with a
// Fisher-Yates on mt19937_64(seed) (portable: no std::shuffle, whose order is unspecified).
PreparedData prepare(const std::vector<Sample>& samples, double field_ut, std::uint64_t seed);

// Shuffles indices 0..n-1 reproducibly (the same Fisher-Yates as prepare()).
std::vector<std::size_t> seeded_permutation(std::size_t n, std::uint64_t seed);

}  // namespace helmcal::calibration
