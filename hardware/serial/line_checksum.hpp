#pragma once
// The line checksum of both serial protocols (docs/protocols.md): "<payload>*HH", HH the XOR of
// every byte of the payload in two upper-case hex digits, as NMEA does. It catches the partial
// and merged lines a lossy link makes, which would otherwise still parse as numbers.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace helmcal::hardware {

std::uint8_t line_xor(std::string_view payload);
// "S,1,2,3" -> "S,1,2,3*2B"
std::string with_checksum(std::string_view payload);
// The payload when the line ends in a correct "*HH", otherwise nullopt.
std::optional<std::string_view> verify_checksum(std::string_view line);

}  // namespace helmcal::hardware
