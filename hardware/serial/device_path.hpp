#pragma once
// Serial paths as a lab writes them (udev's /dev/serial/by-id/usb-...-if00-port0) to the device
// node they point at now (/dev/ttyUSB0). libserialport 0.1.1 looks a port's name up under
// /sys/class/tty/, where a by-id link's name is not (sp_get_port_by_name fails on it), and the node
// behind a link changes when the adapter is replugged: resolve before every (re)open.
#include <string>

namespace helmcal::hardware {

// The device node `path` points at, following every symlink; `path` itself when it is no link
// or cannot be resolved (the open then reports the path as written).
std::string resolve_device_path(const std::string& path);

}  // namespace helmcal::hardware
