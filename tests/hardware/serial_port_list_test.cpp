#include <gtest/gtest.h>

#include "hardware/serial/port_list.hpp"

TEST(SerialPortList, EveryPortHasADevicePathAndTheListIsSorted) {
  const auto ports = helmcal::hardware::list_serial_ports();
  for (std::size_t i = 0; i < ports.size(); ++i) {
    EXPECT_EQ(ports[i].path.rfind("/dev/", 0), 0u) << ports[i].path;
    EXPECT_FALSE(ports[i].description.empty()) << ports[i].path;
    if (!ports[i].usb_vid_pid.empty()) EXPECT_EQ(ports[i].usb_vid_pid.size(), 9u) << ports[i].usb_vid_pid;
    if (i > 0) EXPECT_LE(ports[i - 1].path, ports[i].path);
  }
}
