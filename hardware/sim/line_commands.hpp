#pragma once
// The commands a simulated line-format magnetometer answers (the reference's and a `line`
// sensor's protocol, docs/protocols.md): ID? (identification), Q (one sample now), STREAM ON|OFF,
// RATE <Hz>; anything else is #ERR UNKNOWN. Case does not matter.
#include <functional>
#include <string>

#include "hardware/sim/pty_device.hpp"

namespace helmcal::sim {

struct LineInstrument {
  std::string identification;          // the #ID reply's text after "#ID "
  std::function<void()> send_sample;   // writes one sample line
  bool* streaming = nullptr;           // STREAM ON|OFF sets it; the device's tick reads it
};

// Answers one command line on `pty`.
void answer_line_command(PtyDevice& pty, const std::string& line, const LineInstrument& instrument);

}  // namespace helmcal::sim
