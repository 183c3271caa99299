#include "sequencer/interrupts.hpp"

#include <csignal>

namespace helmcal::sequencer {

namespace {
std::atomic<Interrupts*> g_target{nullptr};
struct sigaction g_old_int {};
struct sigaction g_old_term {};

extern "C" void on_signal(int sig) {
  Interrupts* t = g_target.load();
  if (!t) return;
  if (sig == SIGINT) {
    t->on_interrupt();
  } else {
    t->request_pause();
    t->request_abort();
  }
}
}  // namespace

SignalScope::SignalScope(Interrupts& target) {
  g_target.store(&target);
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: a blocking read on the terminal returns with EINTR
  sigaction(SIGINT, &sa, &g_old_int);
  sigaction(SIGTERM, &sa, &g_old_term);
}

SignalScope::~SignalScope() {
  sigaction(SIGINT, &g_old_int, nullptr);
  sigaction(SIGTERM, &g_old_term, nullptr);
  g_target.store(nullptr);
}

}  // namespace helmcal::sequencer
