#pragma once
// The "live view: http://127.0.0.1:PORT/?token=TOKEN" line `helmcal run --live` and `helmcal
// serve` print before they serve: the tests' way to find the server of a child process.
#include <chrono>
#include <optional>
#include <regex>
#include <string>

#include "support/eventually.hpp"
#include "tests/support/subprocess.hpp"

namespace helmcal::test {

struct LiveUrl {
  unsigned short port = 0;
  std::string token;
};

inline std::optional<LiveUrl> wait_for_url(const test_support::BackgroundProcess& child) {
  std::optional<LiveUrl> url;
  helmcal::testing::eventually(
      [&] {
        std::smatch m;
        const std::string out = child.output();
        if (!std::regex_search(out, m, std::regex(R"(live view: http://127\.0\.0\.1:(\d+)/\?token=([0-9a-f]{32}))")))
          return false;
        url = LiveUrl{static_cast<unsigned short>(std::stoi(m[1])), m[2]};
        return true;
      },
      std::chrono::seconds(30));
  return url;
}

}  // namespace helmcal::test
