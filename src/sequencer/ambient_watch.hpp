#pragma once
// `ambient:` of a procedure (docs/procedures.md, docs/ambient.md): what a campaign does with the
// ambient change d(t) its monitor records beside every point. `watch` flags the points taken while
// the ambient field had moved beyond a threshold (|d| from the earth_field baseline, or d's
// movement within the point), and a calibration from flagged points is not accepted: its verdict
// names the ambient change. `cancel` also takes the monitor's filtered d out of every set-point,
// I = K^-1 (b - E - d), and flags only what the correction left: d's movement within a point, or
// a point's mean d away from the d it cancelled.
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "hardware/units.hpp"

namespace helmcal::sequencer {

using hardware::Vec3;

struct AmbientPolicy {
  enum class Mode { off, watch, cancel };
  Mode mode = Mode::off;
  // The default: a few times a good reference's offset stability, well below a lift's 0.45 uT.
  double threshold_ut = 0.3;
  // cancel: the low-pass time constant over the monitor's d. One sample period of a 50 Hz
  // monitor: a fluxgate's noise (1 nT) is far below a sensor's (~40 nT), so smoothing buys little,
  // while each time constant of lag leaves 1/e of a lift's step uncancelled (docs/ambient.md).
  double filter_s = 0.02;
  // watch: a flagged point is measured again up to this many times, right away, and the last
  // attempt is the one recorded and judged. It repairs a passing movement (a step's edge within
  // the point); a lasting change stays flagged, and refuses the calibration as before.
  int remeasure = 0;
};

// "off", "watch", "cancel": the key's words.
const char* to_string(AmbientPolicy::Mode mode);

// `ambient: watch` (or cancel) or `ambient: {mode: cancel, threshold_ut: 0.3, filter_s: 0.02}`
// (or `{mode: watch, remeasure: 2}`);
// `off` or absent: no watch.
// Throws InputError naming file:line:column.
AmbientPolicy parse_ambient_policy(const std::string& file, const YAML::Node& node);

// One point's ambient change, as the sweep recorded it.
struct AmbientPointRecord {
  std::string orientation;
  long point = 0;
  Vec3 change_ut = Vec3::Zero();  // mean d over the point
  double spread_ut = 0.0;         // how far d moved within it
  Vec3 cancelled_ut = Vec3::Zero();  // the d its set-point took out (cancel; zero otherwise)
};

// The point was taken while the field had moved beyond the threshold: its mean d away from the d
// cancelled (none but for cancel), or d moving within it.
bool ambient_flagged(const AmbientPointRecord& r, double threshold_ut);

struct AmbientSummary {
  long points = 0;
  long flagged = 0;
  double largest_change_ut = 0.0;  // max |d - d cancelled|
  double largest_spread_ut = 0.0;
};
AmbientSummary summarize_ambient(const std::vector<AmbientPointRecord>& records, double threshold_ut);

// The verdict's reason when a watched campaign has flagged points; empty when it has none.
// `cancelled`: the campaign cancelled d, and the flagged points are what it left.
std::string ambient_reason(const AmbientSummary& s, double threshold_ut, bool cancelled = false);

}  // namespace helmcal::sequencer
