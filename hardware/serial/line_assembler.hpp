#pragma once
// Splits a byte stream into lines for every SerialLine backend: terminators "\n", "\r\n" and "\r",
// in any split across reads. Empty lines are dropped; a run longer than kMaxLineBytes without a
// terminator is returned as a line of its own so that noise cannot grow the buffer.
#include <cstddef>
#include <deque>
#include <optional>
#include <string>
#include <string_view>

namespace helmcal::hardware {

class LineAssembler {
 public:
  static constexpr std::size_t kMaxLineBytes = 4096;

  void feed(std::string_view bytes);
  std::optional<std::string> next_line();
  // Drops the complete lines and keeps the line in progress (the newest bytes).
  void drop_complete_lines();
  void clear();

 private:
  std::deque<std::string> lines_;
  std::string partial_;
  bool skip_lf_ = false;      // a "\r" ended the last line: a "\n" right after it belongs to it
};

}  // namespace helmcal::hardware
