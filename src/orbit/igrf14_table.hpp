#pragma once
// The IGRF-14 coefficient table (data/IGRF14.shc), compiled in by CMakeLists.txt.
#include <string_view>

namespace helmcal::orbit {

std::string_view igrf14_shc_text();

}  // namespace helmcal::orbit
