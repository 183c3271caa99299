#include "live/token.hpp"

#include <cstdint>
#include <random>

#include <fmt/format.h>

namespace helmcal::live {

std::string make_token() {
  std::random_device source("/dev/urandom");   // the kernel's CSPRNG, not a seeded engine
  std::string token;
  for (int word = 0; word < 4; ++word) token += fmt::format("{:08x}", static_cast<std::uint32_t>(source()));
  return token;
}

bool token_matches(std::string_view expected, std::string_view given) {
  if (expected.empty() || expected.size() != given.size()) return false;
  unsigned char diff = 0;
  for (std::size_t i = 0; i < expected.size(); ++i) diff |= static_cast<unsigned char>(expected[i] ^ given[i]);
  return diff == 0;
}

}  // namespace helmcal::live
