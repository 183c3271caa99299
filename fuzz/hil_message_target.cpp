// Fuzz target: the hil protocol's line parser (sequencer/hil_protocol.hpp), one line as the
// server's connection hands it over (cut at kMaxLineBytes + 1). Whatever the line, the parser
// returns a message or an error and never throws; every error it returns has a message and can be
// sent back as a reply.
#include <string>

#include "fuzz/fuzz_support.hpp"
#include "fuzz/fuzz_target.hpp"
#include "sequencer/hil_protocol.hpp"

HELMCAL_FUZZ_TARGET(hil_message) {
  std::string_view line = as_text(data, size);
  if (line.size() > sequencer::hil::kMaxLineBytes + 1) line = line.substr(0, sequencer::hil::kMaxLineBytes + 1);
  try {
    const sequencer::hil::Parsed parsed = sequencer::hil::parse_message(line);
    if (const auto* e = std::get_if<sequencer::hil::ProtocolError>(&parsed)) {
      if (e->message.empty()) unexpected("hil_message", "an error without a message");
      const std::string reply = sequencer::hil::error_reply(*e);
      if (reply.empty() || reply.back() != '\n') unexpected("hil_message", "a reply that is not one line");
    }
  } catch (const std::exception& e) {
    unexpected("hil_message", e.what());
  }
  return 0;
}
