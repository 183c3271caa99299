#include "live/live_operator.hpp"

#include <chrono>
#include <istream>
#include <ostream>
#include <thread>

namespace helmcal::live {

struct LiveOperator::Shared {
  std::mutex mutex;
  std::condition_variable changed;
  Asking asking = Asking::nothing;
  std::optional<bool> page_answer;     // set by control() while asking
  std::deque<std::string> lines;       // from the terminal
  bool input_ended = false;
  bool reader_started = false;
};

LiveOperator::LiveOperator(std::istream& in, std::ostream& out, bool assume_yes, sequencer::Interrupts& interrupts)
    : in_(in), out_(out), assume_yes_(assume_yes), interrupts_(interrupts), shared_(std::make_shared<Shared>()) {}

LiveOperator::~LiveOperator() = default;

void LiveOperator::start_reader() {
  if (shared_->reader_started) return;
  shared_->reader_started = true;
  // Detached: a read of the terminal cannot be cancelled; it ends with the process. It owns a
  // share of Shared, so it never touches a destroyed operator.
  std::thread([shared = shared_, &in = in_] {
    std::string line;
    while (std::getline(in, line)) {
      std::lock_guard<std::mutex> lock(shared->mutex);
      shared->lines.push_back(line);
      shared->changed.notify_all();
    }
    std::lock_guard<std::mutex> lock(shared->mutex);
    shared->input_ended = true;
    shared->changed.notify_all();
  }).detach();
}

bool LiveOperator::wait_for_answer(Asking asking, const char* question,
                                   std::optional<bool> (*parse)(const std::string&)) {
  out_ << question << std::flush;
  std::unique_lock<std::mutex> lock(shared_->mutex);
  start_reader();
  shared_->asking = asking;
  shared_->page_answer.reset();
  bool told_ended = false;
  for (;;) {
    if (shared_->page_answer) {
      const bool answer = *shared_->page_answer;
      shared_->asking = Asking::nothing;
      lock.unlock();
      out_ << (answer ? "(answered from the live view)\n" : "(aborted from the live view)\n") << std::flush;
      return answer;
    }
    while (!shared_->lines.empty()) {
      const std::string line = shared_->lines.front();
      shared_->lines.pop_front();
      if (const auto answer = parse(line)) {
        shared_->asking = Asking::nothing;
        return *answer;
      }
      out_ << question << std::flush;
    }
    if (interrupts_.abort_requested()) {
      shared_->asking = Asking::nothing;
      return false;
    }
    if (shared_->input_ended && !told_ended) {
      told_ended = true;
      out_ << "\n    (the terminal's input ended: waiting for the live view)\n" << std::flush;
    }
    // Woken by a line or the page; the timeout is for Ctrl-C twice, which only sets an atomic.
    shared_->changed.wait_for(lock, std::chrono::milliseconds(100));
  }
}

bool LiveOperator::confirm(const std::string& instruction) {
  out_ << sequencer::confirm_banner(instruction);
  if (assume_yes_) {
    out_ << "    (confirmed by --yes)\n";
    return true;
  }
  return wait_for_answer(Asking::confirm, sequencer::kConfirmQuestion, sequencer::parse_confirm_answer);
}

bool LiveOperator::ask_resume(const std::string& where) {
  out_ << sequencer::paused_banner(where);
  return wait_for_answer(Asking::resume, sequencer::kResumeQuestion, sequencer::parse_resume_answer);
}

void LiveOperator::tell(const std::string& line) { out_ << line << "\n" << std::flush; }

ControlResult LiveOperator::control(const std::string& action) {
  std::lock_guard<std::mutex> lock(shared_->mutex);
  if (action == "pause") {
    if (shared_->asking == Asking::resume) return {409, "already paused: resume or abort"};
    interrupts_.request_pause();   // Ctrl-C once
    return {200, "pausing at the next safe point; the outputs go off"};
  }
  if (action == "abort") {
    interrupts_.request_pause();   // Ctrl-C twice
    interrupts_.request_abort();
    if (shared_->asking != Asking::nothing) shared_->page_answer = false;
    shared_->changed.notify_all();
    return {200, "aborting: the coils ramp to zero and the outputs go off"};
  }
  if (action == "resume") {
    if (shared_->asking != Asking::resume) return {409, "the run is not paused"};
    shared_->page_answer = true;
    shared_->changed.notify_all();
    return {200, "resuming"};
  }
  if (action == "confirm") {
    if (shared_->asking != Asking::confirm) return {409, "no prompt is waiting for confirmation"};
    shared_->page_answer = true;
    shared_->changed.notify_all();
    return {200, "confirmed"};
  }
  return {400, "unknown action " + action};
}

}  // namespace helmcal::live
