#include "sequencer/ambient_watch.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "common/yaml_reader.hpp"

namespace helmcal::sequencer {

const char* to_string(AmbientPolicy::Mode mode) {
  switch (mode) {
    case AmbientPolicy::Mode::off:
      return "off";
    case AmbientPolicy::Mode::watch:
      return "watch";
    case AmbientPolicy::Mode::cancel:
      return "cancel";
  }
  return "off";
}

AmbientPolicy parse_ambient_policy(const std::string& file, const YAML::Node& node) {
  AmbientPolicy p;
  if (!node || node.IsNull()) return p;
  const auto mode_of = [&](const std::string& text, const YAML::Node& at) {
    if (text == "off") return AmbientPolicy::Mode::off;
    if (text == "watch") return AmbientPolicy::Mode::watch;
    if (text == "cancel") return AmbientPolicy::Mode::cancel;
    throw yaml::error(file, at, "ambient must be watch, cancel or off (got '" + text + "'): watch flags the points "
                                "taken while the monitor saw the ambient field move, cancel also takes that change "
                                "out of every set-point (docs/ambient.md)");
  };
  if (node.IsScalar()) {
    p.mode = mode_of(node.Scalar(), node);
    return p;
  }
  const yaml::Section f(file, node, "ambient", {"mode", "threshold_ut", "filter_s", "remeasure"});
  if (!f.has("mode")) f.fail("mode", "is missing: give mode: watch (or cancel, or off)");
  p.mode = mode_of(yaml::as_text(file, f.get("mode"), "ambient.mode"), f.get("mode"));
  if (auto t = f.positive("threshold_ut")) p.threshold_ut = *t;
  if (f.has("filter_s")) {
    if (p.mode != AmbientPolicy::Mode::cancel) f.fail("filter_s", "is the filter of mode: cancel: remove it, or cancel");
    if (auto t = f.positive("filter_s")) p.filter_s = *t;
  }
  if (f.has("remeasure")) {
    if (p.mode != AmbientPolicy::Mode::watch) {
      f.fail("remeasure", "is for mode: watch (cancel measures a point it missed again once already): remove it, "
                          "or watch");
    }
    if (auto n = f.integer("remeasure", 0, 10)) p.remeasure = static_cast<int>(*n);
  }
  return p;
}

bool ambient_flagged(const AmbientPointRecord& r, double threshold_ut) {
  return (r.change_ut - r.cancelled_ut).norm() > threshold_ut || r.spread_ut > threshold_ut;
}

AmbientSummary summarize_ambient(const std::vector<AmbientPointRecord>& records, double threshold_ut) {
  AmbientSummary s;
  for (const AmbientPointRecord& r : records) {
    ++s.points;
    if (ambient_flagged(r, threshold_ut)) ++s.flagged;
    s.largest_change_ut = std::max(s.largest_change_ut, (r.change_ut - r.cancelled_ut).norm());
    s.largest_spread_ut = std::max(s.largest_spread_ut, r.spread_ut);
  }
  return s;
}

std::string ambient_reason(const AmbientSummary& s, double threshold_ut, bool cancelled) {
  if (s.flagged == 0) return "";
  if (cancelled) {
    return fmt::format("the ambient field moved beyond ambient.threshold_ut {:.3f} uT at {} of {} points even with "
                       "ambient: cancel (the set-points left |d| up to {:.3f} uT uncancelled, and d moved up to "
                       "{:.3f} uT within a point): measure again when the field is quieter, or see docs/ambient.md",
                       threshold_ut, s.flagged, s.points, s.largest_change_ut, s.largest_spread_ut);
  }
  return fmt::format("the ambient field moved beyond ambient.threshold_ut {:.3f} uT at {} of {} points (the monitor saw "
                     "|d| up to {:.3f} uT from the earth_field baseline, {:.3f} uT within a point) and the campaign "
                     "did not cancel it: measure again when the field is quiet, or see docs/ambient.md",
                     threshold_ut, s.flagged, s.points, s.largest_change_ut, s.largest_spread_ut);
}

}  // namespace helmcal::sequencer
