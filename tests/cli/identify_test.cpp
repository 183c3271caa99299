// `helmcal identify` against the simulated Riden lab (three RD6006 on their own Modbus RTU
// pseudo-terminals, each with the serial number its registers 1-2 hold), and the identify:
// section it prints: with it, a lab whose units came up on each other's ports is refused before
// anything is written.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "tests/support/subprocess.hpp"
#include "tests/support/temp_dir.hpp"
#include "tests/support/source_tree.hpp"
#include "tests/support/text_file.hpp"

namespace {

namespace fs = std::filesystem;
using helmcal::test_support::run_app;
using helmcal::test_support::TempDir;

using helmcal::test_support::kSource;

using helmcal::test_support::read_text;

TEST(IdentifyCli, ReadsEachUnitsModelSerialNumberAndFirmwareAndPrintsTheSection) {
  const auto o = run_app("identify", "--config " + (kSource / "config/simulated-riden.yaml").string());
  EXPECT_EQ(o.exit_code, 0) << o.output;
  for (const char* serial : {"00010000", "00010001", "00010002"}) EXPECT_NE(o.output.find(serial), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("60062 (fits)"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("1.28"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("identify:\n  x: {serial_number: \"00010000\"}\n  y: {serial_number: \"00010001\"}\n"),
            std::string::npos)
      << o.output;
}

// The serial numbers of x and y written the wrong way round, as a lab whose x unit came up on
// y's port looks to helmcal: `check` refuses it naming both axes, and `identify` says which.
TEST(IdentifyCli, ALabWhoseUnitsAreOnEachOthersPortsIsRefused) {
  TempDir dir("identify-swapped");
  std::string text = read_text(kSource / "config/simulated-riden.yaml");
  text += "\nidentify:\n  x: {serial_number: \"00010001\"}\n  y: {serial_number: \"00010000\"}\n";
  std::ofstream(dir.path() / "swapped.yaml") << text;
  const auto check = run_app("check", "--config " + (dir.path() / "swapped.yaml").string() + " --samples 1");
  EXPECT_EQ(check.exit_code, 1) << check.output;
  EXPECT_NE(check.output.find("reports serial number 00010000, but identify.x.serial_number in the lab config is "
                              "00010001 (identify.y's unit: the units of x and y are on each other's ports)"),
            std::string::npos)
      << check.output;
  const auto identify = run_app("identify", "--config " + (dir.path() / "swapped.yaml").string());
  EXPECT_EQ(identify.exit_code, 1) << identify.output;
  EXPECT_NE(identify.output.find("identify.x 00010001 (DIFFERENT)"), std::string::npos) << identify.output;
  // The right way round, the same lab passes.
  text = read_text(kSource / "config/simulated-riden.yaml") +
         "\nidentify:\n  x: {serial_number: \"00010000\"}\n  y: {serial_number: \"00010001\"}\n";
  std::ofstream(dir.path() / "right.yaml") << text;
  const auto ok = run_app("identify", "--config " + (dir.path() / "right.yaml").string());
  EXPECT_EQ(ok.exit_code, 0) << ok.output;
  EXPECT_NE(ok.output.find("identify.x 00010000 (same)"), std::string::npos) << ok.output;
}

}  // namespace
