#include "hardware/tcp_endpoint.hpp"

#include <exception>

#include "common/error.hpp"

namespace helmcal::hardware {

std::pair<std::string, int> parse_tcp_endpoint(const std::string& endpoint) {
  const std::string prefix = "tcp://";
  const auto colon = endpoint.rfind(':');
  if (endpoint.rfind(prefix, 0) != 0 || colon == std::string::npos || colon <= prefix.size()) {
    throw InputError("simulation control endpoint '" + endpoint + "' must look like tcp://127.0.0.1:PORT");
  }
  const std::string host = endpoint.substr(prefix.size(), colon - prefix.size());
  int port = 0;
  try {
    std::size_t used = 0;
    port = std::stoi(endpoint.substr(colon + 1), &used);
    if (used != endpoint.size() - colon - 1) port = -1;
  } catch (const std::exception&) {
    port = -1;
  }
  if (port <= 0 || port > 65535) {
    throw InputError("simulation control endpoint '" + endpoint + "' has no valid port (1..65535)");
  }
  return {host, port};
}

}  // namespace helmcal::hardware
