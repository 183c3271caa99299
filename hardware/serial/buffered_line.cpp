#include "hardware/serial/buffered_line.hpp"

#include <array>
#include <string_view>

namespace helmcal::hardware {

std::optional<std::string> BufferedLine::read_line(std::chrono::milliseconds timeout) {
  using Clock = std::chrono::steady_clock;
  const auto deadline = Clock::now() + timeout;
  std::array<char, 512> buffer{};
  while (true) {
    if (auto line = assembler_.next_line()) return line;
    const auto remaining = std::chrono::ceil<std::chrono::milliseconds>(deadline - Clock::now());
    if (remaining.count() <= 0) {
      // Bytes that are already here still count: a zero timeout means "only what has arrived".
      const std::size_t n = read_ready(buffer.data(), buffer.size());
      if (n == 0) return std::nullopt;
      assembler_.feed(std::string_view(buffer.data(), n));
      if (auto line = assembler_.next_line()) return line;
      return std::nullopt;
    }
    const std::size_t n = read_some(buffer.data(), buffer.size(), remaining);
    if (n > 0) assembler_.feed(std::string_view(buffer.data(), n));
  }
}

void BufferedLine::discard_input() {
  const bool maybe_cut = drop_os_input();
  std::array<char, 512> buffer{};
  // Bounded: a device that streams faster than we drain must not keep us here.
  for (int i = 0; i < 256; ++i) {
    const std::size_t n = read_ready(buffer.data(), buffer.size());
    if (n == 0) break;
    assembler_.feed(std::string_view(buffer.data(), n));
  }
  assembler_.drop_received(maybe_cut);
}

}  // namespace helmcal::hardware
