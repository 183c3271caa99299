#include "sequencer/interrupts.hpp"

namespace helmcal::sequencer {

namespace {
// Signal context: Interrupts only stores atomics.
void route(OperatorSignal signal, void* context) {
  auto* target = static_cast<Interrupts*>(context);
  if (signal == OperatorSignal::interrupt) {
    target->on_interrupt();
  } else {
    target->request_pause();
    target->request_abort();
  }
}
}  // namespace

SignalScope::SignalScope(Interrupts& target) : scope_(route, &target) {}

}  // namespace helmcal::sequencer
