#include "hardware/sim_avr/twi_slave.hpp"


extern "C" {
#include <avr_twi.h>
#include <sim_avr.h>
#include <sim_io.h>
#include <sim_irq.h>
}

namespace helmcal::sim_avr {

struct TwiSlave::State {
  TwiDevice device;
  std::function<void()> before;
  avr_t* avr = nullptr;
  avr_irq_t* irq = nullptr;  // [TWI_IRQ_INPUT] to the AVR, [TWI_IRQ_OUTPUT] from it
  bool selected = false;
};

namespace {

using Slave = TwiSlave::State;

// simavr's TWI master sends one message per bus event: msg holds the conditions, addr the 8-bit
// address byte (7-bit address << 1 | R/W), data the byte. A slave answers with ACK or READ.
void on_bus(avr_irq_t*, std::uint32_t value, void* param) {
  auto* s = static_cast<Slave*>(param);
  avr_twi_msg_irq_t v;
  v.u.v = value;
  const std::uint8_t msg = static_cast<std::uint8_t>(v.u.twi.msg);
  const std::uint8_t addr = static_cast<std::uint8_t>(v.u.twi.addr);
  if (s->before) s->before();
  if ((msg & TWI_COND_STOP) != 0) {
    if (s->selected && s->device.stop) s->device.stop();
    s->selected = false;
  }
  if ((msg & TWI_COND_START) != 0) {
    s->selected = (addr >> 1) == s->device.address;
    if (s->selected) {
      if (s->device.start) s->device.start((addr & 1) != 0);
      avr_raise_irq(s->irq + TWI_IRQ_INPUT, avr_twi_irq_msg(TWI_COND_ACK, addr, 1));
    }
  }
  if (!s->selected) return;
  if ((msg & TWI_COND_WRITE) != 0) {
    avr_raise_irq(s->irq + TWI_IRQ_INPUT, avr_twi_irq_msg(TWI_COND_ACK, addr, 1));
    if (s->device.write) s->device.write(static_cast<std::uint8_t>(v.u.twi.data));
  }
  if ((msg & TWI_COND_READ) != 0) {
    const std::uint8_t data = s->device.read ? s->device.read() : 0;
    avr_raise_irq(s->irq + TWI_IRQ_INPUT, avr_twi_irq_msg(TWI_COND_READ, addr, data));
  }
}

}  // namespace

TwiSlave::TwiSlave(avr_t* avr, TwiDevice device, std::function<void()> before) : state_(std::make_unique<State>()) {
  state_->device = std::move(device);
  state_->before = std::move(before);
  state_->avr = avr;
  static const char* names[2] = {"8>twi.in", "8<twi.out"};
  state_->irq = avr_alloc_irq(&avr->irq_pool, 0, 2, names);
  avr_irq_register_notify(state_->irq + TWI_IRQ_OUTPUT, on_bus, state_.get());
  avr_connect_irq(state_->irq + TWI_IRQ_INPUT, avr_io_getirq(avr, AVR_IOCTL_TWI_GETIRQ(0), TWI_IRQ_INPUT));
  avr_connect_irq(avr_io_getirq(avr, AVR_IOCTL_TWI_GETIRQ(0), TWI_IRQ_OUTPUT), state_->irq + TWI_IRQ_OUTPUT);
}

// The IRQs themselves belong to the AVR's pool, which avr_terminate() releases.
TwiSlave::~TwiSlave() {
  avr_irq_unregister_notify(state_->irq + TWI_IRQ_OUTPUT, on_bus, state_.get());
  avr_unconnect_irq(state_->irq + TWI_IRQ_INPUT, avr_io_getirq(state_->avr, AVR_IOCTL_TWI_GETIRQ(0), TWI_IRQ_INPUT));
  avr_unconnect_irq(avr_io_getirq(state_->avr, AVR_IOCTL_TWI_GETIRQ(0), TWI_IRQ_OUTPUT), state_->irq + TWI_IRQ_OUTPUT);
}

}  // namespace helmcal::sim_avr
