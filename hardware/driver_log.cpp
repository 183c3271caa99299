#include "hardware/driver_log.hpp"

#include <spdlog/spdlog.h>

namespace helmcal::hardware {

DriverLog default_driver_log() { return spdlog::default_logger(); }

}  // namespace helmcal::hardware
