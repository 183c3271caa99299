#include "hardware/serial/port_list.hpp"

#include <libserialport.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>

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

std::vector<std::string> names_leading_to(const std::string& dir, const std::string& device) {
  namespace fs = std::filesystem;
  std::vector<std::string> out;
  std::error_code ec;
  const fs::path target = fs::canonical(device, ec);
  if (ec || !fs::is_directory(dir, ec)) return out;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    std::error_code link_ec;
    if (!entry.is_symlink(link_ec)) continue;
    const fs::path leads_to = fs::canonical(entry.path(), link_ec);
    if (!link_ec && leads_to == target) out.push_back(entry.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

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
  return with_stable_names(std::move(result), "/dev/serial");
}

std::vector<PortInfo> with_stable_names(std::vector<PortInfo> ports, const std::string& serial_dir) {
  for (PortInfo& info : ports) {
    info.by_path = names_leading_to(serial_dir + "/by-path", info.path);
    info.by_id = names_leading_to(serial_dir + "/by-id", info.path);
  }
  std::sort(ports.begin(), ports.end(), [](const PortInfo& a, const PortInfo& b) { return a.path < b.path; });
  return ports;
}

}  // namespace helmcal::hardware
