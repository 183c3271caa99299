#include "common/signals.hpp"

#include <atomic>

namespace helmcal {

namespace {
std::atomic<const SignalScope*> g_active{nullptr};
static_assert(std::atomic<const SignalScope*>::is_always_lock_free, "read in a signal handler");
}  // namespace

void deliver_operator_signal(int signal_number) {
  const SignalScope* scope = g_active.load();
  if (!scope) return;
  scope->handler_(signal_number == SIGINT ? OperatorSignal::interrupt : OperatorSignal::terminate, scope->context_);
}

namespace {
extern "C" void on_operator_signal(int signal_number) { deliver_operator_signal(signal_number); }
}  // namespace

SignalScope::SignalScope(Handler handler, void* context)
    : handler_(handler), context_(context), enclosing_(g_active.exchange(this)) {
  struct sigaction sa {};
  sa.sa_handler = on_operator_signal;
  sigemptyset(&sa.sa_mask);
  // No SA_RESTART: a blocking read on the terminal or a poll() returns with EINTR at once, so
  // the waiter sees the signal now rather than at its next timeout.
  sa.sa_flags = 0;
  sigaction(SIGINT, &sa, &old_int_);
  sigaction(SIGTERM, &sa, &old_term_);
}

SignalScope::~SignalScope() {
  sigaction(SIGINT, &old_int_, nullptr);
  sigaction(SIGTERM, &old_term_, nullptr);
  g_active.store(enclosing_);
}

}  // namespace helmcal
