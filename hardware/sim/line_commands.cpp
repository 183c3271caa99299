#include "hardware/sim/line_commands.hpp"

#include <cctype>
#include <sstream>

namespace helmcal::sim {

void answer_line_command(PtyDevice& pty, const std::string& line, const LineInstrument& instrument) {
  std::istringstream in(line);
  std::string cmd;
  std::string arg;
  in >> cmd >> arg;
  for (char& ch : cmd) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  for (char& ch : arg) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  if (cmd == "ID?") {
    pty.send_line("#ID " + instrument.identification);
  } else if (cmd == "Q") {
    instrument.send_sample();
  } else if (cmd == "STREAM" && (arg == "ON" || arg == "OFF")) {
    *instrument.streaming = arg == "ON";
    pty.send_line("#OK STREAM " + arg);
  } else if (cmd == "RATE") {
    double r = 0;
    try {
      r = std::stod(arg);
    } catch (const std::exception&) {
    }
    if (!(r > 0 && r <= 1000)) {
      pty.send_line("#ERR RATE " + arg + ": use 0.1 to 1000 Hz");
      return;
    }
    pty.set_tick_period(tick_period_of(r));
    pty.send_line("#OK RATE " + arg);
  } else if (!cmd.empty()) {
    pty.send_line("#ERR UNKNOWN " + line.substr(0, 40));
  }
}

}  // namespace helmcal::sim
