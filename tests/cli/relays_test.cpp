// `helmcal relays`: the relay board's click test against the simulated Riden lab (three RD6006
// and a Modbus relay board, each on its own pseudo-terminal). Each relay is named as it is
// energised and released after the operator's answer; an unconfirmed relay fails the test.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "tests/support/subprocess.hpp"
#include "tests/support/temp_dir.hpp"
#include "tests/support/source_tree.hpp"

namespace {

namespace fs = std::filesystem;
using helmcal::test_support::run_app;
using helmcal::test_support::TempDir;

using helmcal::test_support::kSource;

helmcal::test_support::RunResult relays_with_answers(const std::string& answers) {
  TempDir dir("relays");
  std::ofstream(dir.path() / "answers.txt") << answers;
  return run_app("relays", "--config " + (kSource / "config/simulated-riden.yaml").string() + " < " +
                               (dir.path() / "answers.txt").string());
}

TEST(RelaysCli, EachRelayIsNamedEnergisedAndReleasedAsTheOperatorConfirms) {
  const auto o = relays_with_answers("y\ny\nyes\n");
  EXPECT_EQ(o.exit_code, 0) << o.output;
  std::size_t at = 0;
  for (const char* axis : {"x", "y", "z"}) {
    const std::string named = std::string(axis) + ": energising the " + axis + " coil's polarity relay (coil ";
    at = o.output.find(named, at);
    ASSERT_NE(at, std::string::npos) << named << " in order:\n" << o.output;
    at = o.output.find(std::string(axis) + ": released", at);
    ASSERT_NE(at, std::string::npos) << o.output;
  }
  EXPECT_NE(o.output.find("every relay confirmed"), std::string::npos) << o.output;
}

TEST(RelaysCli, ARelayTheOperatorDoesNotConfirmFailsTheTest) {
  const auto o = relays_with_answers("y\nn\n");  // y not confirmed, z: no answer at all
  EXPECT_EQ(o.exit_code, 1) << o.output;
  EXPECT_NE(o.output.find("not confirmed: y, z"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("z: released"), std::string::npos) << "released even without an answer:\n" << o.output;
}

}  // namespace
