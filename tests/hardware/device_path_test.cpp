// /dev/serial/by-id/ style symlinks resolved to the device node before every (re)open, with
// symlinks to real pseudo-terminals standing in for udev's links.
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "hardware/hardware_error.hpp"
#include "hardware/serial/device_path.hpp"
#include "hardware/serial/serial_backends.hpp"
#include "hardware/serial_line.hpp"
#include "tests/support/pty.hpp"
#include "tests/support/temp_dir.hpp"

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using helmcal::hardware::resolve_device_path;

using helmcal::test_support::Pty;

// A folder like /dev/serial/by-id/, removed afterwards.
struct ByIdFolder {
  helmcal::test_support::TempDir scratch{"by-id"};
  fs::path dir = scratch.path();
  fs::path link_to(const std::string& target, const std::string& name = "usb-1a86_USB_Serial-if00-port0") const {
    const fs::path link = dir / name;
    fs::remove(link);
    fs::create_symlink(target, link);
    return link;
  }
};

TEST(DevicePath, ALinkResolvesToTheDeviceNodeAndAPlainPathStays) {
  Pty pty;
  ByIdFolder by_id;
  const fs::path link = by_id.link_to(pty.path);
  EXPECT_EQ(resolve_device_path(link.string()), pty.path);
  // udev's links are relative (../../ttyUSB0) and may chain: both resolve.
  const fs::path chained = by_id.link_to(link.filename().string(), "chained");
  EXPECT_EQ(resolve_device_path(chained.string()), pty.path);
  EXPECT_EQ(resolve_device_path(pty.path), pty.path);
  EXPECT_EQ(resolve_device_path("/dev/ttyUSB-not-there"), "/dev/ttyUSB-not-there");
  // A dangling link stays as written, so the open error names what the lab config says.
  const fs::path dangling = by_id.link_to("/dev/ttyUSB-not-there", "dangling");
  EXPECT_EQ(resolve_device_path(dangling.string()), dangling.string());
}

TEST(DevicePath, EveryReopenFollowsTheLinkToItsCurrentNode) {
  // The adapter is replugged and comes back as another node: the same by-id path reaches it.
  Pty first;
  Pty second;
  ByIdFolder by_id;
  const fs::path link = by_id.link_to(first.path);
  auto line = helmcal::hardware::make_serial_line({.path = link.string()});
  line->open();
  first.send("from-first\n");
  EXPECT_EQ(line->read_line(1000ms).value_or("<timeout>"), "from-first");
  line->close();
  by_id.link_to(second.path);
  line->open();
  second.send("from-second\n");
  first.send("stale-first\n");
  EXPECT_EQ(line->read_line(1000ms).value_or("<timeout>"), "from-second");
  line->close();
}

TEST(DevicePath, LibserialportIsGivenTheNodeNotTheLink) {
  // libserialport 0.1.1 looks names up under /sys/class/tty/ and fails on a by-id name. It cannot
  // open a pseudo-terminal either, but its error now names the node it was given.
  Pty pty;
  ByIdFolder by_id;
  const fs::path link = by_id.link_to(pty.path);
  auto line = helmcal::hardware::make_serial_line({.path = link.string(), .backend = "serialport"});
  try {
    line->open();
    line->close();
    GTEST_SKIP() << "this libserialport opens pseudo-terminals";
  } catch (const helmcal::hardware::HardwareError& e) {
    EXPECT_NE(std::string(e.what()).find(link.string() + " (-> " + pty.path + ")"), std::string::npos) << e.what();
  }
}

}  // namespace
