// `helmcal play` as an operator runs it: the real executable on the built-in simulated lab.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

#include "runfolder/calibration_file.hpp"
#include "tests/support/subprocess.hpp"
#include "tests/support/temp_dir.hpp"

namespace helmcal {
namespace {

namespace fs = std::filesystem;

using Outcome = test_support::RunResult;

Outcome run_play(const std::string& args) { return test_support::run_app("play", args); }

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

// The simulated lab with its supply link paced as a stock Riden's (8 requests per second).
void write_paced_lab(const fs::path& path) {
  const fs::path config = fs::path(HELMCAL_SOURCE_DIR) / "config";
  std::ifstream in(config / "simulated.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const auto& [from, to] : {std::pair<std::string, std::string>{"register_map: presets/",
                                                                     "register_map: " + (config / "presets").string() + "/"},
                                 {"    retries: 2\n", "    retries: 2\n    max_requests_per_s: 8\n"}}) {
    const auto at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  }
  std::ofstream(path) << text;
}

// Five updates a second, each costing the status, setpoint and readback requests of three
// channels on the one link: paced at 8 per second that is refused at the first fast sample,
// before anything moves, naming the speed the lab keeps and the key that paces it.
TEST(PlayCli, AProfileFasterThanTheLinksRequestBudgetExitsTwo) {
  test_support::TempDir dir("play-cli");
  write_paced_lab(dir.path() / "paced.yaml");
  std::ofstream(dir.path() / "p.csv") << "t_s,bx_ut,by_ut,bz_ut\n0,0,0,0\n0.2,1,0,0\n";
  const fs::path run = dir.path() / "run";
  const Outcome o = run_play((dir.path() / "p.csv").string() + " --config " + (dir.path() / "paced.yaml").string() +
                             " --out " + run.string() + " --yes");
  EXPECT_EQ(o.exit_code, 2) << o.output;
  EXPECT_NE(o.output.find("p.csv:3"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("the lab keeps this profile up to speed"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("raise supply.link.max_requests_per_s"), std::string::npos) << o.output;
  EXPECT_FALSE(fs::exists(run));
}

// A cage calibration reused: the second play measures no Earth field, takes E_hat and K from the
// first run's cage.json and reports the drift since; a corrupt cage file is bad input.
TEST(PlayCli, ACageFileFromAnEarlierRunReplacesTheEarthFieldStep) {
  test_support::TempDir dir("play-cli");
  std::ofstream(dir.path() / "p.csv") << "t_s,bx_ut,by_ut,bz_ut\n0,0,0,0\n0.3,10,0,0\n";
  const fs::path first = dir.path() / "first";
  const Outcome a = run_play((dir.path() / "p.csv").string() + " --out " + first.string() + " --yes");
  ASSERT_EQ(a.exit_code, 0) << a.output;
  ASSERT_TRUE(fs::exists(first / "cage.json"));

  const fs::path second = dir.path() / "second";
  const Outcome b = run_play((dir.path() / "p.csv").string() + " --cage " + (first / "cage.json").string() +
                             " --out " + second.string() + " --yes");
  ASSERT_EQ(b.exit_code, 0) << b.output;
  EXPECT_FALSE(fs::exists(second / "earth_field.json")) << "the Earth field was measured again";
  EXPECT_EQ(line_count(second / "playback.csv"), 3u);
  std::ifstream json(second / "playback.json");
  const std::string text((std::istreambuf_iterator<char>(json)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("drift_since_cage_ut"), std::string::npos) << text;

  std::ofstream(dir.path() / "bad.json") << "{\"schema_version\": 1, \"earth";
  const fs::path third = dir.path() / "third";
  const Outcome c = run_play((dir.path() / "p.csv").string() + " --cage " + (dir.path() / "bad.json").string() +
                             " --out " + third.string() + " --yes");
  EXPECT_EQ(c.exit_code, 2) << c.output;
  EXPECT_NE(c.output.find("bad.json"), std::string::npos) << c.output;
  EXPECT_FALSE(fs::exists(third));
}


// A cage file is bound to the text of the lab config it was measured with: the same lab under a
// config whose text differs (here one comment line) is refused, exit 2, no run folder.
TEST(PlayCli, ACageFileFromAnotherLabConfigsTextIsRefused) {
  test_support::TempDir dir("play-cli");
  std::ofstream(dir.path() / "p.csv") << "t_s,bx_ut,by_ut,bz_ut\n0,0,0,0\n0.3,10,0,0\n";
  const fs::path first = dir.path() / "first";
  ASSERT_EQ(run_play((dir.path() / "p.csv").string() + " --out " + first.string() + " --yes").exit_code, 0);
  const fs::path config = fs::path(HELMCAL_SOURCE_DIR) / "config";
  std::ifstream in(config / "simulated.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string from = "register_map: presets/";
  const auto at = text.find(from);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, from.size(), "register_map: " + (config / "presets").string() + "/");
  std::ofstream(dir.path() / "other.yaml") << "# another lab config's text\n" << text;
  const fs::path second = dir.path() / "second";
  const Outcome o = run_play((dir.path() / "p.csv").string() + " --config " + (dir.path() / "other.yaml").string() +
                             " --cage " + (first / "cage.json").string() + " --out " + second.string() + " --yes");
  EXPECT_EQ(o.exit_code, 2) << o.output;
  EXPECT_NE(o.output.find("measured with another lab config"), std::string::npos) << o.output;
  EXPECT_FALSE(fs::exists(second));
}

// --calibration: a missing, corrupt or rejected file is bad input before anything moves; a good
// one adds the check's columns to playback.csv and its block to playback.json.
TEST(PlayCli, ACalibrationIsCheckedInTheLoopAndABadOneIsRefused) {
  test_support::TempDir dir("play-cli");
  std::ofstream(dir.path() / "p.csv") << "t_s,bx_ut,by_ut,bz_ut\n0,20,0,0\n0.3,0,20,0\n";
  calibration::CalibrationReport good;
  good.field_ut = 50.0;
  good.verdict.accepted = true;
  runfolder::write_calibration_json((dir.path() / "good.json").string(), good);
  calibration::CalibrationReport rejected = good;
  rejected.verdict = {false, {"test: rejected"}};
  runfolder::write_calibration_json((dir.path() / "rejected.json").string(), rejected);
  std::ofstream(dir.path() / "corrupt.json") << "{\"field_ut\": ";
  for (const char* bad : {"missing.json", "corrupt.json", "rejected.json"}) {
    const fs::path run = dir.path() / (std::string("run-") + bad);
    const Outcome o = run_play((dir.path() / "p.csv").string() + " --calibration " + (dir.path() / bad).string() +
                               " --out " + run.string() + " --yes");
    EXPECT_EQ(o.exit_code, 2) << bad << "\n" << o.output;
    EXPECT_NE(o.output.find(bad), std::string::npos) << o.output;
    EXPECT_FALSE(fs::exists(run)) << bad;
  }
  const fs::path run = dir.path() / "run";
  const Outcome o = run_play((dir.path() / "p.csv").string() + " --calibration " + (dir.path() / "good.json").string() +
                             " --out " + run.string() + " --yes");
  ASSERT_EQ(o.exit_code, 0) << o.output;
  std::ifstream rows(run / "playback.csv");
  std::string header;
  std::getline(rows, header);
  EXPECT_NE(header.find(",scalar_error_z_ut"), std::string::npos) << header;
  std::ifstream json(run / "playback.json");
  const std::string text((std::istreambuf_iterator<char>(json)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("\"calibration_check\""), std::string::npos) << text;
}

// `helmcal play --resume DIR` alone continues an interrupted playback from the folder's copies
// (procedure, lab config, profile.csv), also once the original profile has changed; given that
// changed profile, the resume is refused. The failure hint gives the short form.
TEST(PlayCli, AResumeGivenOnlyTheFolderPlaysTheProfileTheRunStartedWith) {
  test_support::TempDir dir("play-cli-resume");
  const fs::path profile = dir.path() / "p.csv";
  std::string rows = "t_s,bx_ut,by_ut,bz_ut\n";
  constexpr int kRows = 51;  // 10 s at 0.2 s: longer than the 6 s before the interrupt
  for (int i = 0; i < kRows; ++i) rows += std::to_string(0.2 * i) + "," + std::to_string(i % 2 == 0 ? 10 : -10) + ",0,0\n";
  std::ofstream(profile) << rows;
  const fs::path run = dir.path() / "run";
  // SIGINT while it plays; with nothing at stdin to answer the pause, the engine aborts.
  const Outcome interrupted = test_support::run_shell("timeout --preserve-status -s INT 6 " +
                                                     std::string(HELMCAL_BINARY) + " play " + profile.string() +
                                                     " --out " + run.string() + " < /dev/null");
  ASSERT_EQ(interrupted.exit_code, 1) << interrupted.output;
  EXPECT_NE(interrupted.output.find("continue it with `helmcal play --resume " + run.string() + "`"),
            std::string::npos)
      << interrupted.output;
  ASSERT_TRUE(fs::exists(run / "profile.csv"));
  EXPECT_LT(line_count(run / "playback.csv"), kRows + 1u) << "the playback ended before the interrupt";

  std::ofstream(profile, std::ios::app) << "10.2,0,0,0\n";  // edited after the run started
  const Outcome changed = run_play(profile.string() + " --yes --resume " + run.string());
  EXPECT_EQ(changed.exit_code, 2) << changed.output;
  EXPECT_NE(changed.output.find("differs from the one this playback started with"), std::string::npos)
      << changed.output;

  const Outcome resumed = run_play("--yes --resume " + run.string());
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_EQ(line_count(run / "playback.csv"), kRows + 1u) << "every update of the original profile once";
}

}  // namespace
}  // namespace helmcal
