#pragma once
// Faults a simulated serial instrument injects on demand (config `faults:` or set_faults()).
namespace helmcal::sim {

struct SerialFaults {
  double garbage_probability = 0;  // per line: a line of noise is sent before it
  double partial_probability = 0;  // per line: it is cut short and runs into the next one
  bool stalled = false;            // nothing is sent; commands still get no reply
  bool unplugged = false;          // the pseudo-terminal closes; it comes back when cleared
  bool overflow = false;           // (sensor) every axis reads -4096
};

}  // namespace helmcal::sim
