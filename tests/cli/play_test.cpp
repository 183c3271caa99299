// `helmcal play` as an operator runs it: the real executable on the built-in simulated lab.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "tests/support/temp_dir.hpp"

namespace helmcal {
namespace {

namespace fs = std::filesystem;

struct Outcome {
  int exit_code = -1;
  std::string output;
};

Outcome run_play(const std::string& args) {
  const std::string command = std::string(HELMCAL_BINARY) + " play " + args + " 2>&1";
  Outcome o;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return o;
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), buf.size(), pipe) != nullptr) o.output += buf.data();
  const int status = pclose(pipe);
  o.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return o;
}

std::size_t line_count(const fs::path& p) {
  std::ifstream in(p);
  std::size_t n = 0;
  std::string line;
  while (std::getline(in, line)) ++n;
  return n;
}

TEST(PlayCli, PlaysAProfileOnTheSimulatedLab) {
  test_support::TempDir dir("play-cli");
  std::ofstream(dir.path() / "p.csv") << "t_s,bx_ut,by_ut,bz_ut,note\n0,0,0,0,a\n0.2,20,0,0,b\n0.4,0,-20,10,c\n";
  const fs::path run = dir.path() / "run";
  const Outcome o = run_play((dir.path() / "p.csv").string() + " --out " + run.string() + " --yes");
  ASSERT_EQ(o.exit_code, 0) << o.output;
  EXPECT_EQ(line_count(run / "playback.csv"), 4u);
  EXPECT_TRUE(fs::exists(run / "playback.json"));
  EXPECT_TRUE(fs::exists(run / "earth_field.json"));
  EXPECT_GT(line_count(run / "playback_samples.csv"), 3u);
}

TEST(PlayCli, AProfileTheSupplyCannotFollowExitsTwoBeforeAnythingMoves) {
  test_support::TempDir dir("play-cli");
  std::ofstream(dir.path() / "big.csv") << "t_s,bx_ut,by_ut,bz_ut\n0,0,0,0\n1,30,0,0\n2,70,0,0\n";
  std::ofstream(dir.path() / "fast.csv") << "t_s,bx_ut,by_ut,bz_ut\n0,0,0,0\n0.01,30,0,0\n";
  const fs::path run = dir.path() / "run";
  const Outcome big = run_play((dir.path() / "big.csv").string() + " --out " + run.string() + " --yes");
  EXPECT_EQ(big.exit_code, 2) << big.output;
  EXPECT_NE(big.output.find("big.csv:4: t_s = 2 s"), std::string::npos) << big.output;
  EXPECT_NE(big.output.find("allows 3 A"), std::string::npos) << big.output;
  const Outcome fast = run_play((dir.path() / "fast.csv").string() + " --out " + run.string() + " --yes");
  EXPECT_EQ(fast.exit_code, 2) << fast.output;
  EXPECT_NE(fast.output.find("fast.csv:3"), std::string::npos) << fast.output;
  EXPECT_NE(fast.output.find("slews at most 20 A/s"), std::string::npos) << fast.output;
  EXPECT_FALSE(fs::exists(run));
}

}  // namespace
}  // namespace helmcal
