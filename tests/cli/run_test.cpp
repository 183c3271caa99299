// `helmcal validate` and `helmcal run` as a user calls them.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "tests/integration/sim_campaign.hpp"

namespace {

namespace fs = std::filesystem;

struct Result {
  int code = -1;
  std::string output;
};

Result sh(const std::string& cmd) {
  Result r;
  FILE* p = ::popen((cmd + " 2>&1").c_str(), "r");
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), buf.size(), p)) r.output += buf.data();
  const int status = ::pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::string first_line(const fs::path& p) {
  std::ifstream in(p);
  std::string line;
  std::getline(in, line);
  return line;
}

TEST(RunCli, BrokenProceduresExitTwoWithTheirMessageAndTouchNoHardware) {
  const fs::path dir = fs::path(HELMCAL_SOURCE_DIR) / "tests/data/procedures/bad";
  const std::string out = helmcal::test::fresh_dir("cli-bad");
  for (const char* name : {"unknown_step", "unreachable", "flip_mismatch", "wrong_type"}) {
    const fs::path file = dir / (std::string(name) + ".yaml");
    const std::string expected = file.string() + ":" + first_line(fs::path(file).replace_extension(".expected"));
    const Result v = sh(std::string(HELMCAL_BINARY) + " validate " + file.string());
    EXPECT_EQ(v.code, 2) << v.output;
    EXPECT_NE(v.output.find(expected), std::string::npos) << v.output;
    // run refuses before creating the run folder or starting the (simulated) lab.
    const std::string run_dir = out + "/" + name;
    const Result r = sh(std::string(HELMCAL_BINARY) + " run " + file.string() + " --yes --out " + run_dir);
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find(expected), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(run_dir)) << "a refused run created " << run_dir;
  }
  fs::remove_all(out);
}

TEST(RunCli, QuickCheckRunsAndWritesTheRunFolderNeverOverwritingIt) {
  const std::string out = helmcal::test::fresh_dir("cli-run") + "/run";
  const std::string cmd = std::string(HELMCAL_BINARY) + " run " + HELMCAL_SOURCE_DIR +
                          "/procedures/quick-check.yaml --config " + HELMCAL_SOURCE_DIR +
                          "/tests/integration/sim-fast.yaml --yes --out " + out;
  const Result r = sh(cmd);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("results in"), std::string::npos);
  EXPECT_NE(r.output.find("Earth field"), std::string::npos);
  for (const char* f : {"procedure.yaml", "lab.yaml", "campaign.log", "measurements.csv", "earth_field.json",
                        "dataset.csv", "calibration.json", "combine.json", "journal.jsonl", "run.json"}) {
    EXPECT_TRUE(fs::exists(out + "/" + f)) << f;
  }
  const Result again = sh(cmd);
  EXPECT_EQ(again.code, 2) << again.output;
  EXPECT_NE(again.output.find("already exists"), std::string::npos) << again.output;
  const Result resume_done = sh(std::string(HELMCAL_BINARY) + " run " + HELMCAL_SOURCE_DIR +
                                "/procedures/quick-check.yaml --config " + HELMCAL_SOURCE_DIR +
                                "/tests/integration/sim-fast.yaml --yes --resume " + out);
  EXPECT_EQ(resume_done.code, 2) << resume_done.output;
  fs::remove_all(fs::path(out).parent_path());
}

}  // namespace
