#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "hardware/serial/port_list.hpp"
#include "tests/support/pty.hpp"
#include "tests/support/temp_dir.hpp"

namespace {

// Checks what every listed port must carry: a device path, a description, a well-formed USB id
// when it has one, its stable names, and its place in the order.
void expect_well_formed(const std::vector<helmcal::hardware::PortInfo>& ports) {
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

}  // namespace

// The kernel lists no pseudo-terminal as a serial port, so a machine without adapters lists
// none: the ports this machine has are checked as they are, and three real pseudo-terminals,
// named by a /dev/serial-like folder of links as udev names adapters, go through the same
// naming and sorting (with_stable_names) and must all come out, each with exactly its names.
TEST(SerialPortList, EveryPortHasADevicePathAndTheListIsSorted) {
  namespace fs = std::filesystem;
  using helmcal::hardware::PortInfo;
  expect_well_formed(helmcal::hardware::list_serial_ports());

  helmcal::test_support::Pty a, b, c;
  const helmcal::test_support::TempDir serial("dev-serial");
  fs::create_directories(serial.path() / "by-path");
  fs::create_directories(serial.path() / "by-id");
  const fs::path a_by_path = serial.path() / "by-path" / "pci-0000:00:14.0-usb-0:1:1.0-port0";
  const fs::path b_by_path = serial.path() / "by-path" / "pci-0000:00:14.0-usb-0:2:1.0-port0";
  const fs::path b_by_id = serial.path() / "by-id" / "usb-FTDI_FT232R_USB_UART_A10K1234-if00-port0";
  fs::create_symlink(a.path, a_by_path);
  fs::create_symlink(b.path, b_by_path);
  fs::create_symlink(b.path, b_by_id);
  // Found out of order, as an enumeration may find them; c has no stable name.
  std::vector<PortInfo> found;
  for (const auto* pty : {&c, &a, &b}) found.push_back(PortInfo{pty->path, "pseudo-terminal", "", "", {}, {}});
  found[2].usb_vid_pid = "0403:6001";

  const std::vector<PortInfo> ports = helmcal::hardware::with_stable_names(found, serial.path().string());
  expect_well_formed(ports);
  ASSERT_EQ(ports.size(), 3u);
  const auto find = [&](const std::string& path) -> const PortInfo* {
    for (const PortInfo& p : ports)
      if (p.path == path) return &p;
    return nullptr;
  };
  const PortInfo* pa = find(a.path);
  const PortInfo* pb = find(b.path);
  const PortInfo* pc = find(c.path);
  ASSERT_TRUE(pa && pb && pc) << "a pseudo-terminal went missing";
  EXPECT_EQ(pa->by_path, std::vector<std::string>{a_by_path.string()});
  EXPECT_TRUE(pa->by_id.empty());
  EXPECT_EQ(pb->by_path, std::vector<std::string>{b_by_path.string()});
  EXPECT_EQ(pb->by_id, std::vector<std::string>{b_by_id.string()});
  EXPECT_EQ(pb->usb_vid_pid, "0403:6001");
  EXPECT_TRUE(pc->by_path.empty());
  EXPECT_TRUE(pc->by_id.empty());
}

// The stable names of a port are the symlinks that lead to it, as udev makes them under
// /dev/serial/by-path and by-id; here a scratch folder of links to a scratch file stands in.
TEST(SerialPortList, TheNamesLeadingToAPortAreTheLinksThatResolveToIt) {
  namespace fs = std::filesystem;
  const helmcal::test_support::TempDir scratch("by-path");
  const fs::path& dir = scratch.path();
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
}
