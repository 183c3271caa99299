#include "live/live_address.hpp"

#include <boost/asio/ip/address.hpp>

#include <charconv>

#include <fmt/format.h>

#include "common/error.hpp"

namespace helmcal::live {

LiveAddress parse_live_address(const std::string& text, const char* option) {
  const std::string usage = fmt::format("{} {}: give HOST:PORT, e.g. 127.0.0.1:8080 (port 0: a free one)", option, text);
  const auto colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size()) throw InputError(usage);
  std::string host = text.substr(0, colon);
  if (host.size() > 2 && host.front() == '[' && host.back() == ']') host = host.substr(1, host.size() - 2);
  const std::string port_text = text.substr(colon + 1);
  unsigned port = 0;
  const auto [end, ec] = std::from_chars(port_text.data(), port_text.data() + port_text.size(), port);
  if (ec != std::errc() || end != port_text.data() + port_text.size() || port > 65535) {
    throw InputError(fmt::format("{} {}: the port '{}' is not a number from 0 to 65535", option, text, port_text));
  }
  boost::system::error_code bad;
  const auto address = boost::asio::ip::make_address(host, bad);
  if (bad) throw InputError(fmt::format("{} {}: '{}' is not an IP address: give one, e.g. 127.0.0.1:8080", option, text, host));
  return {host, static_cast<unsigned short>(port), address.is_loopback()};
}

}  // namespace helmcal::live
