#pragma once
// "tcp://HOST:PORT", the form a lab config names a TCP service in (simulation_control). The
// drivers validate it while loading a config; the simulator's control client connects to it.
#include <string>
#include <utility>

namespace helmcal::hardware {

// "tcp://HOST:PORT" -> {HOST, PORT}; throws InputError for anything else.
std::pair<std::string, int> parse_tcp_endpoint(const std::string& endpoint);

}  // namespace helmcal::hardware
