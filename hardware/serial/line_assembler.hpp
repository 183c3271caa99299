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
  // Drops everything received so far. A line in progress was started before this call, so the
  // rest of it is skipped when it arrives: the first line returned afterwards began after the call.
  // (A sample sent before a flush must never pass as a fresh one: after a field change it holds
  // the old field.) `stream_cut`: bytes were dropped before they reached us, so the next bytes may
  // be the tail of a line whose head is gone; skip to the next terminator whatever is held now.
  void drop_received(bool stream_cut = false);
  void clear();

 private:
  std::deque<std::string> lines_;
  std::string partial_;
  bool skip_lf_ = false;      // a "\r" ended the last line: a "\n" right after it belongs to it
  bool skip_to_end_ = false;  // the line arriving now began before drop_received()
};

}  // namespace helmcal::hardware
