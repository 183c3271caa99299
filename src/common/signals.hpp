#pragma once
// The one owner of the process's SIGINT and SIGTERM handlers. Whoever needs to hear the operator's
// Ctrl-C (the engine's Interrupts, the bring-up commands' StopSignal) opens a SignalScope with a
// handler; the previous handlers, and an enclosing scope, come back when it closes.
#include <csignal>

namespace helmcal {

enum class OperatorSignal { interrupt, terminate };  // SIGINT (Ctrl-C), SIGTERM

class SignalScope {
 public:
  // Runs in signal context: it may only touch lock-free atomics (no locks, no allocation, no I/O).
  using Handler = void (*)(OperatorSignal signal, void* context);

  SignalScope(Handler handler, void* context);
  ~SignalScope();
  SignalScope(const SignalScope&) = delete;
  SignalScope& operator=(const SignalScope&) = delete;

 private:
  friend void deliver_operator_signal(int signal_number);

  Handler handler_;
  void* context_;
  const SignalScope* enclosing_;
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

}  // namespace helmcal
