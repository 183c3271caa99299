#include "hardware/coil_geometry_config.hpp"

#include <fmt/format.h>

namespace helmcal::hardware {
namespace {

constexpr const char* kAxes[3] = {"x", "y", "z"};

// A scalar for all three pairs, or one value per pair.
yaml::Triple per_axis_numbers(const yaml::Section& g, std::string_view key) {
  const YAML::Node v = g.get(key);
  if (v.IsScalar()) {
    const double one = *g.number(key);
    return {one, one, one};
  }
  return *g.triple(key);
}

}  // namespace

std::optional<CoilGeometry> parse_coil_geometry(const yaml::Section& parent, std::string_view key) {
  if (!parent.has(key)) return std::nullopt;
  const yaml::Section g = parent.child(key, {"shape", "size_m", "spacing_m"});
  for (const char* required : {"shape", "size_m", "spacing_m"}) {
    if (!g.has(required)) {
      throw g.error_at(parent.get(key), fmt::format("{} is missing {}: give shape (square or round), size_m (side or "
                                                    "diameter) and spacing_m (between the pair's coils)",
                                                    parent.name(key), required));
    }
  }
  CoilGeometry out;
  const YAML::Node shape = g.get("shape");
  for (std::size_t i = 0; i < 3; ++i) {
    const YAML::Node one = shape.IsSequence() ? shape[i] : shape;
    if (shape.IsSequence() && shape.size() != 3) g.fail("shape", "must be one shape or three, [x, y, z]");
    const std::string name = shape.IsSequence() ? fmt::format("{}[{}]", g.name("shape"), i) : g.name("shape");
    const std::string text = yaml::as_text(g.file(), one, name);
    if (text != "square" && text != "round") {
      throw g.error_at(one, fmt::format("{} must be square or round (got '{}')", name, text));
    }
    out.axes[i].shape = text == "round" ? CoilShape::round : CoilShape::square;
  }
  const yaml::Triple size = per_axis_numbers(g, "size_m");
  const yaml::Triple spacing = per_axis_numbers(g, "spacing_m");
  for (std::size_t i = 0; i < 3; ++i) {
    if (!(size[i] > 0.0 && size[i] <= 100.0)) {
      g.fail("size_m", fmt::format("must be the {} pair's side (square) or diameter (round) in m, above 0 (got {})",
                                   kAxes[i], size[i]));
    }
    if (!(spacing[i] >= 0.0 && spacing[i] <= 3.0 * size[i])) {
      g.fail("spacing_m", fmt::format("must be the distance between the {} pair's coils in m, 0 to 3 sizes "
                                      "(got {} for size {})",
                                      kAxes[i], spacing[i], size[i]));
    }
    out.axes[i].size_m = size[i];
    out.axes[i].spacing_m = spacing[i];
  }
  return out;
}

}  // namespace helmcal::hardware
