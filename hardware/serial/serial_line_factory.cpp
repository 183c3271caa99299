#include <filesystem>
#include <system_error>

#include "common/error.hpp"
#include "hardware/serial/device_path.hpp"
#include "hardware/serial/serial_backends.hpp"

namespace helmcal::hardware {

std::string choose_backend(const SerialSettings& settings) {
  const std::string& b = settings.backend;
  if (b == "serialport" || b == "asio" || b == "tcp") return b;
  if (b != "auto" && !b.empty()) {
    throw InputError("serial backend '" + b + "' for " + settings.path +
                     ": use auto, serialport, asio or tcp");
  }
  if (settings.path.rfind("tcp://", 0) == 0) return "tcp";
  // Follow symlinks (udev's /dev/serial/by-id/..., the simulator's stable links) to the device.
  std::error_code ec;
  const std::string resolved = resolve_device_path(settings.path);
  if (resolved.rfind("/dev/pts/", 0) == 0 || resolved == "/dev/ptmx") return "asio";
  // libserialport finds ports through /sys/class/tty; what it does not list, Asio can still open.
  const std::string name = std::filesystem::path(resolved).filename().string();
  if (!name.empty() && std::filesystem::exists("/sys/class/tty/" + name + "/device", ec)) return "serialport";
  return "asio";
}

std::unique_ptr<SerialLine> make_serial_line(const SerialSettings& settings, Clock& clock) {
  if (settings.path.empty()) throw InputError("serial path is empty: set serial.path, e.g. /dev/ttyUSB0");
  const std::string backend = choose_backend(settings);
  if (backend == "tcp") {
    if (settings.path.rfind("tcp://", 0) != 0) {
      throw InputError("serial backend tcp needs a path tcp://host:port, got '" + settings.path + "'");
    }
    return make_tcp_serial_line(settings, clock);
  }
  if (backend == "asio") return make_asio_serial_line(settings, clock);
  return make_serialport_line(settings, clock);
}

}  // namespace helmcal::hardware
