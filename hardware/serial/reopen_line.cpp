#include "hardware/serial/reopen_line.hpp"

#include <thread>

#include "hardware/hardware_error.hpp"
#include "hardware/serial_line.hpp"

namespace helmcal::hardware {

void reopen_line(SerialLine& line, int attempts, std::chrono::milliseconds delay, const std::function<void()>& restart,
                 const std::string& device, const std::string& first_error, const std::string& what_to_check) {
  line.close();
  std::string last = first_error;
  for (int attempt = 1; attempt <= attempts; ++attempt) {
    std::this_thread::sleep_for(delay * attempt);
    try {
      line.open();
      restart();
      return;
    } catch (const HardwareError& e) {
      last = e.what();
      line.close();
    }
  }
  throw HardwareError(device + ": the line failed and " + std::to_string(attempts) +
                      " reopen attempts did not bring it back (" + last + "): " + what_to_check);
}

}  // namespace helmcal::hardware
