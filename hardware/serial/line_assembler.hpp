#pragma once
// Splits a byte stream into lines for every SerialLine backend: terminators "\n", "\r\n" and "\r",
// in any split across reads. Empty lines are dropped; a run longer than kMaxLineBytes without a
// terminator is returned as a line of its own so that noise cannot grow the buffer. Each line keeps
// the stamp of the feed() that brought its first byte: the caller's "this arrived no earlier than".
#include <chrono>
#include <cstddef>
#include <deque>
#include <optional>
#include <string>
#include <string_view>

namespace helmcal::hardware {

class LineAssembler {
 public:
  using Stamp = std::chrono::steady_clock::time_point;
  struct Line {
    std::string text;
    Stamp began_after;  // the stamp given with the line's first byte
  };
  static constexpr std::size_t kMaxLineBytes = 4096;

  void feed(std::string_view bytes, Stamp began_after = {});
  std::optional<std::string> next_line();
  std::optional<Line> next_stamped_line();
  // Drops everything received so far. A line in progress was started before this call, so the
  // rest of it is skipped when it arrives: the first line returned afterwards began after the call.
  // (A sample sent before a flush must never pass as a fresh one: after a field change it holds
  // the old field.) `stream_cut`: bytes were dropped before they reached us, so the next bytes may
  // be the tail of a line whose head is gone; skip to the next terminator whatever is held now,
  // unless the first byte after the cut is '#' (kReplyMarker) or a terminator: by the protocols
  // (docs/protocols.md) every line that is not a sample starts with '#' and no line holds '#'
  // elsewhere, so such a line began after the cut. Without this, a device that was idle when the
  // host flushed would lose its reply to the next command (0.3-0.5 s of retry on every open).
  void drop_received(bool stream_cut = false);
  static constexpr char kReplyMarker = '#';
  void clear();

 private:
  std::deque<Line> lines_;
  std::string partial_;
  Stamp partial_began_after_{};
  bool skip_lf_ = false;      // a "\r" ended the last line: a "\n" right after it belongs to it
  bool skip_to_end_ = false;  // the line arriving now began before drop_received()
  bool maybe_tail_ = false;   // bytes were cut and nothing is held: the next byte decides
};

}  // namespace helmcal::hardware
