#pragma once
// --live HOST:PORT as the operator types it: "127.0.0.1:0" (the default, a free port),
// "0.0.0.0:8080", "[::1]:8080". Bad text is an InputError (exit 2) that says what to write.
#include <string>

namespace helmcal::live {

struct LiveAddress {
  std::string host;
  unsigned short port = 0;
  bool loopback = true;    // false: anyone who reaches the machine can open the page
};

inline constexpr const char* kDefaultLiveAddress = "127.0.0.1:0";

// `option` names the command-line option in messages ("--live", "--listen").
LiveAddress parse_live_address(const std::string& text, const char* option = "--live");

}  // namespace helmcal::live
