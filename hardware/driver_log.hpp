#pragma once
// The logger a driver writes its warnings to (a retried request, a reconnect, a channel it could
// not zero). Injected like the Clock: a command with a run folder passes its campaign logger, so
// these lines land in that run's campaign.log beside the engine's; the commands without one (identify,
// relays, field, guard) keep the default, spdlog's default logger on stderr.
#include <spdlog/logger.h>

#include <memory>

namespace helmcal::hardware {

using DriverLog = std::shared_ptr<spdlog::logger>;

// spdlog's default logger: where a driver's warnings go without a run folder.
DriverLog default_driver_log();

// `log`, or the default when it is null.
inline DriverLog driver_log_or_default(DriverLog log) { return log ? std::move(log) : default_driver_log(); }

}  // namespace helmcal::hardware
