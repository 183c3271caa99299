#pragma once
// Bringing a serial instrument back after its line failed (a USB adapter unplugged and replugged),
// shared by the HMC5883L bridge and the reference magnetometer.
#include <chrono>
#include <functional>
#include <string>

namespace helmcal::hardware {

class SerialLine;

// Closes `line`, then reopens it up to `attempts` times, waiting delay, 2 delay, ... before each
// try and running `restart` (the device's start-up commands) after each open. Throws
// HardwareError "<device>: the line failed and N reopen attempts did not bring it back (<last
// error>): <what_to_check>" when none succeeds.
void reopen_line(SerialLine& line, int attempts, std::chrono::milliseconds delay, const std::function<void()>& restart,
                 const std::string& device, const std::string& first_error, const std::string& what_to_check);

}  // namespace helmcal::hardware
