#include "hardware/serial/buffered_line.hpp"

#include <array>
#include <string_view>

namespace helmcal::hardware {

std::optional<std::string> BufferedLine::read_line(std::chrono::milliseconds timeout) {
  auto line = read_received_line(timeout);
  if (!line) return std::nullopt;
  return std::move(line->text);
}

std::optional<SerialLine::ReceivedLine> BufferedLine::read_received_line(std::chrono::milliseconds timeout) {
  // The timeout is real time, whatever clock stamps the lines: the bytes come in real time.
  using Real = std::chrono::steady_clock;
  const auto deadline = Real::now() + timeout;
  std::array<char, 512> buffer{};
  while (true) {
    if (auto line = assembler_.next_stamped_line()) return ReceivedLine{std::move(line->text), line->began_after};
    // Bytes that are already here arrived before now, at some time after the line was last found
    // idle; only when nothing is here does "now" become the stamp of what comes next. (A zero
    // timeout thus means "only what has arrived".)
    const std::size_t ready = read_ready(buffer.data(), buffer.size());
    if (ready > 0) {
      assembler_.feed(std::string_view(buffer.data(), ready), idle_at_);
      continue;
    }
    idle_at_ = clock_.now();
    const auto remaining = std::chrono::ceil<std::chrono::milliseconds>(deadline - Real::now());
    if (remaining.count() <= 0) return std::nullopt;
    const std::size_t n = read_some(buffer.data(), buffer.size(), remaining);
    if (n > 0) assembler_.feed(std::string_view(buffer.data(), n), idle_at_);
  }
}

void BufferedLine::discard_input() {
  // What has arrived is read and dropped; the operating system's input is not flushed (no
  // tcflush, no sp_flush), for two reasons found with scripts/flush-soak.sh:
  // - A flush can cut a line on its way, and the assembler cannot tell the tail of a cut line
  //   from a line that began after the flush, so the first line after every flush that did not
  //   end a held line was skipped as a maybe-tail. With the simulator, which writes a line at a
  //   time, the flush falls between lines nearly always: the first fresh sample was dropped and
  //   a read after a flush took 1 to 2 sample periods (1.5 on average, over 2 with any jitter:
  //   191 of 3000 reads at 1 kHz) where 0 to 1 is the stream's own.
  // - FIONREAD, which the drain after the flush used, counts only the line discipline's buffer:
  //   bytes still in the tty's flip buffers, waiting for the kernel's worker (late under load),
  //   passed the drain and reached the reader afterwards as if new. read_ready() now says
  //   "nothing" only when the worker has run (a tty's poll and read wait for it), so draining
  //   drops them as well as a flush did, and nothing is cut.
  // A flush before every playback update once left the simulated stream silent for the whole 2 s
  // sample timeout. No path in this layer, the backends or the simulator's writer swallows a
  // flowing stream for that long (read for one and soaked, docs/reliability.md "Flush and read").
  // What does give that message on a flowing stream is this process being held up across a wait:
  // the flush made every reading wait for the device's next line, and a stop of the process in
  // that wait let the deadline pass before the simulator, stopped with it, could write. The
  // drivers' SampleDeadline (deadline.hpp) no longer counts such a stop as the stream's silence.
  std::array<char, 512> buffer{};
  // Bounded: a device that streams faster than we drain must not keep us here. 128 kB is more
  // than a tty holds (4 kB in the line discipline, 64 kB of flip buffers).
  for (int i = 0; i < 256; ++i) {
    const std::size_t n = read_ready(buffer.data(), buffer.size());
    if (n == 0) break;
    assembler_.feed(std::string_view(buffer.data(), n), idle_at_);
  }
  assembler_.drop_received();
}

}  // namespace helmcal::hardware
