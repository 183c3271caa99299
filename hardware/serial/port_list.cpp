#include "hardware/serial/port_list.hpp"

#include <libserialport.h>

#include <algorithm>
#include <cstdio>

#include "hardware/hardware_error.hpp"

namespace helmcal::hardware {
namespace {

std::string text_or_empty(const char* s) { return s != nullptr ? std::string(s) : std::string(); }

const char* transport_name(sp_transport t) {
  switch (t) {
    case SP_TRANSPORT_USB: return "USB";
    case SP_TRANSPORT_BLUETOOTH: return "Bluetooth";
    default: return "native";
  }
}

}  // namespace

std::vector<PortInfo> list_serial_ports() {
  sp_port** ports = nullptr;
  if (sp_list_ports(&ports) != SP_OK) {
    char* message = sp_last_error_message();
    const std::string why = text_or_empty(message);
    sp_free_error_message(message);
    throw HardwareError("cannot list serial ports (" + why + "): check that /sys/class/tty is readable");
  }
  std::vector<PortInfo> result;
  for (sp_port** p = ports; *p != nullptr; ++p) {
    PortInfo info;
    info.path = text_or_empty(sp_get_port_name(*p));
    info.description = text_or_empty(sp_get_port_description(*p));
    const sp_transport transport = sp_get_port_transport(*p);
    if (info.description.empty()) info.description = transport_name(transport);
    if (transport == SP_TRANSPORT_USB) {
      int vid = 0;
      int pid = 0;
      if (sp_get_port_usb_vid_pid(*p, &vid, &pid) == SP_OK) {
        char buffer[16];
        std::snprintf(buffer, sizeof buffer, "%04x:%04x", vid & 0xFFFF, pid & 0xFFFF);
        info.usb_vid_pid = buffer;
      }
      info.serial_number = text_or_empty(sp_get_port_usb_serial(*p));
    }
    result.push_back(std::move(info));
  }
  sp_free_port_list(ports);
  std::sort(result.begin(), result.end(), [](const PortInfo& a, const PortInfo& b) { return a.path < b.path; });
  return result;
}

}  // namespace helmcal::hardware
