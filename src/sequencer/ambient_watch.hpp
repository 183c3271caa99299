#pragma once
// `ambient:` of a procedure (docs/procedures.md, docs/ambient.md): what a campaign does with the
// ambient change d(t) its monitor records beside every point. `watch` flags the points taken while
// the ambient field had moved beyond a threshold (|d| from the earth_field baseline, or d's
// movement within the point), and a calibration from flagged points is not accepted: its verdict
// names the ambient change.
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "hardware/units.hpp"

namespace helmcal::sequencer {

using hardware::Vec3;

struct AmbientPolicy {
  enum class Mode { off, watch };
  Mode mode = Mode::off;
  // The default: a few times a good reference's offset stability, well below a lift's 0.45 uT.
  double threshold_ut = 0.3;
};

// `ambient: watch` or `ambient: {mode: watch, threshold_ut: 0.3}`; `off` or absent: no watch.
// Throws InputError naming file:line:column.
AmbientPolicy parse_ambient_policy(const std::string& file, const YAML::Node& node);

// One point's ambient change, as the sweep recorded it.
struct AmbientPointRecord {
  std::string orientation;
  long point = 0;
  Vec3 change_ut = Vec3::Zero();  // mean d over the point
  double spread_ut = 0.0;         // how far d moved within it
};

// The point was taken while the field had moved beyond the threshold.
bool ambient_flagged(const AmbientPointRecord& r, double threshold_ut);

struct AmbientSummary {
  long points = 0;
  long flagged = 0;
  double largest_change_ut = 0.0;  // max |d|
  double largest_spread_ut = 0.0;
};
AmbientSummary summarize_ambient(const std::vector<AmbientPointRecord>& records, double threshold_ut);

// The verdict's reason when a watched campaign has flagged points; empty when it has none.
std::string ambient_reason(const AmbientSummary& s, double threshold_ut);

}  // namespace helmcal::sequencer
