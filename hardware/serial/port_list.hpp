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
  // The stable names udev gives the port: /dev/serial/by-path/... (one per USB socket) and
  // /dev/serial/by-id/... (from the adapter's descriptors: identical for adapters without a
  // serial number, such as the CH340 of a Riden or a Nano clone). Sorted; empty when none.
  std::vector<std::string> by_path;
  std::vector<std::string> by_id;
};

// The entries of `dir` that are symlinks leading to `device` (compared after resolving both),
// as full paths, sorted. A missing `dir` gives none.
std::vector<std::string> names_leading_to(const std::string& dir, const std::string& device);

// `ports` with the stable names the links under `serial_dir` give them (by_path from
// serial_dir/by-path, by_id from serial_dir/by-id; udev's is /dev/serial), sorted by path: what
// list_serial_ports makes of what libserialport found. Apart so that a test can hand it
// pseudo-terminals and a folder of links, which no kernel lists as serial ports.
std::vector<PortInfo> with_stable_names(std::vector<PortInfo> ports, const std::string& serial_dir);

// Lists the ports libserialport sees (pseudo-terminals are not among them). Sorted by path.
// Throws HardwareError if the system cannot be enumerated.
std::vector<PortInfo> list_serial_ports();

}  // namespace helmcal::hardware
