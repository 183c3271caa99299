#include "common/version.hpp"
namespace helmcal {
const char* version() { return "0.1.0"; }
}  // namespace helmcal
