#pragma once
// The source tree the tests were built from (HELMCAL_SOURCE_DIR): the shipped configs,
// procedures and test data are read from there, never copied.
#include <filesystem>

namespace helmcal::test_support {

inline const std::filesystem::path kSource{HELMCAL_SOURCE_DIR};

}  // namespace helmcal::test_support
