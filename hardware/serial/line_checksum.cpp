#include "hardware/serial/line_checksum.hpp"

namespace helmcal::hardware {

std::uint8_t line_xor(std::string_view payload) {
  std::uint8_t x = 0;
  for (const char c : payload) x ^= static_cast<std::uint8_t>(c);
  return x;
}

std::string with_checksum(std::string_view payload) {
  static constexpr char kHex[] = "0123456789ABCDEF";
  const std::uint8_t x = line_xor(payload);
  std::string line(payload);
  line.push_back('*');
  line.push_back(kHex[x >> 4]);
  line.push_back(kHex[x & 0x0F]);
  return line;
}

std::optional<std::string_view> verify_checksum(std::string_view line) {
  if (line.size() < 3 || line[line.size() - 3] != '*') return std::nullopt;
  auto hex = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    return -1;
  };
  const int hi = hex(line[line.size() - 2]);
  const int lo = hex(line[line.size() - 1]);
  if (hi < 0 || lo < 0) return std::nullopt;
  const std::string_view payload = line.substr(0, line.size() - 3);
  if (line_xor(payload) != static_cast<std::uint8_t>(hi * 16 + lo)) return std::nullopt;
  return payload;
}

}  // namespace helmcal::hardware
