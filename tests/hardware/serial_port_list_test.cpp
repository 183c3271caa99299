#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "hardware/serial/port_list.hpp"

TEST(SerialPortList, EveryPortHasADevicePathAndTheListIsSorted) {
  const auto ports = helmcal::hardware::list_serial_ports();
  for (std::size_t i = 0; i < ports.size(); ++i) {
    EXPECT_EQ(ports[i].path.rfind("/dev/", 0), 0u) << ports[i].path;
    EXPECT_FALSE(ports[i].description.empty()) << ports[i].path;
    if (!ports[i].usb_vid_pid.empty()) {
      EXPECT_EQ(ports[i].usb_vid_pid.size(), 9u) << ports[i].usb_vid_pid;
    }
    if (i > 0) {
      EXPECT_LE(ports[i - 1].path, ports[i].path);
    }
  }
}

// The stable names of a port are the symlinks that lead to it, as udev makes them under
// /dev/serial/by-path and by-id; here a scratch folder of links to a scratch file stands in.
TEST(SerialPortList, TheNamesLeadingToAPortAreTheLinksThatResolveToIt) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("helmcal-by-path-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "by-path");
  std::ofstream(dir / "ttyUSB0").put('x');
  std::ofstream(dir / "ttyUSB1").put('x');
  fs::create_symlink(dir / "ttyUSB0", dir / "by-path" / "pci-0000:00:14.0-usb-0:2:1.0-port0");
  fs::create_symlink("../ttyUSB1", dir / "by-path" / "pci-0000:00:14.0-usb-0:1:1.0-port0");  // relative, as udev's
  fs::create_symlink(dir / "ttyUSB0", dir / "by-path" / "another-name-for-0");
  const auto names = helmcal::hardware::names_leading_to((dir / "by-path").string(), (dir / "ttyUSB0").string());
  EXPECT_EQ(names, (std::vector<std::string>{(dir / "by-path" / "another-name-for-0").string(),
                                             (dir / "by-path" / "pci-0000:00:14.0-usb-0:2:1.0-port0").string()}));
  const auto one = helmcal::hardware::names_leading_to((dir / "by-path").string(), (dir / "ttyUSB1").string());
  EXPECT_EQ(one, (std::vector<std::string>{(dir / "by-path" / "pci-0000:00:14.0-usb-0:1:1.0-port0").string()}));
  EXPECT_TRUE(helmcal::hardware::names_leading_to((dir / "by-id").string(), (dir / "ttyUSB0").string()).empty());
  fs::remove_all(dir);
}
