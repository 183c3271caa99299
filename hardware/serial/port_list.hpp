#pragma once
// The serial ports of this machine with their USB descriptions, for `helmcal ports`.
#include <string>
#include <vector>

namespace helmcal::hardware {

struct PortInfo {
  std::string path;           // "/dev/ttyUSB0"
  std::string description;    // "FT232R USB UART", or the transport when there is none
  std::string usb_vid_pid;    // "0403:6001", empty unless USB
  std::string serial_number;  // USB serial number, empty unless USB and known
};

// Lists the ports libserialport sees (pseudo-terminals are not among them). Sorted by path.
// Throws HardwareError if the system cannot be enumerated.
std::vector<PortInfo> list_serial_ports();

}  // namespace helmcal::hardware
