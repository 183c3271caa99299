#include "hardware/serial/line_assembler.hpp"

namespace helmcal::hardware {

void LineAssembler::feed(std::string_view bytes, Stamp began_after) {
  for (const char c : bytes) {
    if (maybe_tail_) {
      maybe_tail_ = false;
      // A terminator or a reply marker first: the line boundary is here, nothing was cut.
      skip_to_end_ = !(c == '\n' || c == '\r' || c == kReplyMarker);
    }
    if (skip_lf_) {
      skip_lf_ = false;
      if (c == '\n') continue;
    }
    if (c == '\n' || c == '\r') {
      // A "\r" completes its line at once (a device that ends lines with "\r" alone must not
      // wait for the next line); the "\n" of a "\r\n" is swallowed when it arrives.
      skip_lf_ = (c == '\r');
      if (skip_to_end_) {
        skip_to_end_ = false;
        continue;
      }
      if (!partial_.empty()) lines_.push_back({std::move(partial_), partial_began_after_});
      partial_.clear();
      continue;
    }
    if (skip_to_end_) continue;
    if (partial_.empty()) partial_began_after_ = began_after;
    partial_.push_back(c);
    if (partial_.size() >= kMaxLineBytes) {
      lines_.push_back({std::move(partial_), partial_began_after_});
      partial_.clear();
    }
  }
}

std::optional<std::string> LineAssembler::next_line() {
  auto line = next_stamped_line();
  if (!line) return std::nullopt;
  return std::move(line->text);
}

std::optional<LineAssembler::Line> LineAssembler::next_stamped_line() {
  if (lines_.empty()) return std::nullopt;
  Line line = std::move(lines_.front());
  lines_.pop_front();
  return line;
}

void LineAssembler::drop_received(bool stream_cut) {
  lines_.clear();
  skip_to_end_ = skip_to_end_ || !partial_.empty();
  maybe_tail_ = stream_cut && !skip_to_end_;
  partial_.clear();
}

void LineAssembler::clear() {
  lines_.clear();
  partial_.clear();
  skip_lf_ = false;
  skip_to_end_ = false;
  maybe_tail_ = false;
}

}  // namespace helmcal::hardware
