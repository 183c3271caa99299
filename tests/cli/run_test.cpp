// `helmcal validate` and `helmcal run` as a user calls them.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <utility>
#include <vector>

#include "tests/integration/sim_campaign.hpp"
#include "tests/support/temp_dir.hpp"
#include "tests/support/subprocess.hpp"

namespace {

namespace fs = std::filesystem;

using helmcal::test_support::RunResult;

using helmcal::test_support::run_shell;

std::string first_line(const fs::path& p) {
  std::ifstream in(p);
  std::string line;
  std::getline(in, line);
  return line;
}

TEST(RunCli, BrokenProceduresExitTwoWithTheirMessageAndTouchNoHardware) {
  const fs::path dir = fs::path(HELMCAL_SOURCE_DIR) / "tests/data/procedures/bad";
  const helmcal::test_support::TempDir out_scratch("cli-bad");
  const std::string out = out_scratch.path().string();
  for (const char* name : {"unknown_step", "unreachable", "flip_mismatch", "wrong_type"}) {
    const fs::path file = dir / (std::string(name) + ".yaml");
    const std::string expected = file.string() + ":" + first_line(fs::path(file).replace_extension(".expected"));
    const RunResult v = run_shell(std::string(HELMCAL_BINARY) + " validate " + file.string());
    EXPECT_EQ(v.exit_code, 2) << v.output;
    EXPECT_NE(v.output.find(expected), std::string::npos) << v.output;
    // run refuses before creating the run folder or starting the (simulated) lab.
    const std::string run_dir = out + "/" + name;
    const RunResult r = run_shell(std::string(HELMCAL_BINARY) + " run " + file.string() + " --yes --out " + run_dir);
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find(expected), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(run_dir)) << "a refused run created " << run_dir;
  }
}

// The shipped simulated lab with `from` replaced by `to` in its text, written to `path`; the
// preset path made absolute so the copy resolves it from any folder.
void write_changed_lab(const fs::path& path, const std::string& from, const std::string& to) {
  const fs::path config = fs::path(HELMCAL_SOURCE_DIR) / "config";
  std::ifstream in(config / "simulated.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto replace = [&](const std::string& a, const std::string& b) {
    const auto at = text.find(a);
    ASSERT_NE(at, std::string::npos) << a;
    text.replace(at, a.size(), b);
  };
  replace("register_map: presets/", "register_map: " + (config / "presets").string() + "/");
  replace(from, to);
  std::ofstream(path) << text;
}

TEST(RunCli, ASupplyLimitOverTheSimulatedDevicesIsBadInputBeforeAnythingMoves) {
  // supply.limits.max_current_a (3 A) above what the simulated supply accepts: the drivers would
  // command currents the device refuses mid-run. That is the config's mistake: exit 2, no run folder.
  const helmcal::test_support::TempDir out_scratch("cli-limit");
  const std::string out = out_scratch.path().string();
  const fs::path lab = fs::path(out) / "lab.yaml";
  write_changed_lab(lab, "    max_current_a: 3.2", "    max_current_a: 0.3");
  const std::string procedure = std::string(HELMCAL_SOURCE_DIR) + "/procedures/quick-check.yaml";
  const std::string expected = "supply.limits.max_current_a is 3 A but the simulated supply allows only 0.3 A";
  const RunResult v = run_shell(std::string(HELMCAL_BINARY) + " validate " + procedure + " --config " + lab.string());
  EXPECT_EQ(v.exit_code, 2) << v.output;
  EXPECT_NE(v.output.find(lab.string() + ":"), std::string::npos) << v.output;
  EXPECT_NE(v.output.find(expected), std::string::npos) << v.output;
  const std::string run_dir = out + "/run";
  const RunResult r =
      run_shell(std::string(HELMCAL_BINARY) + " run " + procedure + " --config " + lab.string() + " --yes --out " + run_dir);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(expected), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(run_dir)) << "a refused run created " << run_dir;
}

// The predicted campaign time follows the lab's request budget: the same procedure at 8 requests
// per second is predicted in minutes, not seconds (every ramp step's three writes take 375 ms).
TEST(RunCli, ValidatePrintsThePredictedCampaignTimeFromTheLabsFigures) {
  const helmcal::test_support::TempDir out_scratch("cli-predict");
  const std::string out = out_scratch.path().string();
  const std::string procedure = std::string(HELMCAL_SOURCE_DIR) + "/procedures/quick-check.yaml";
  const fs::path fast = fs::path(out) / "fast.yaml";
  const fs::path paced = fs::path(out) / "paced.yaml";
  write_changed_lab(fast, "    retries: 2\n", "    retries: 2\n");
  write_changed_lab(paced, "    retries: 2\n", "    retries: 2\n    max_requests_per_s: 8\n");
  const RunResult f = run_shell(std::string(HELMCAL_BINARY) + " validate " + procedure + " --config " + fast.string());
  const RunResult p = run_shell(std::string(HELMCAL_BINARY) + " validate " + procedure + " --config " + paced.string());
  ASSERT_EQ(f.exit_code, 0) << f.output;
  ASSERT_EQ(p.exit_code, 0) << p.output;
  const auto predicted = [](const std::string& text) {
    const auto at = text.find("campaign time predicted ");
    return at == std::string::npos ? std::string() : text.substr(at, text.find('\n', at) - at);
  };
  EXPECT_NE(predicted(f.output).find(" s (operator prompts excluded: 4)"), std::string::npos) << f.output;
  EXPECT_EQ(predicted(f.output).find("min"), std::string::npos) << f.output;
  EXPECT_NE(predicted(p.output).find(" min "), std::string::npos) << p.output;
}

TEST(RunCli, QuickCheckRunsAndWritesTheRunFolderNeverOverwritingIt) {
  const helmcal::test_support::TempDir out_scratch("cli-run");
  const std::string out = out_scratch.path().string() + "/run";
  const std::string cmd = std::string(HELMCAL_BINARY) + " run " + HELMCAL_SOURCE_DIR +
                          "/procedures/quick-check.yaml --config " + HELMCAL_SOURCE_DIR +
                          "/tests/integration/sim-fast.yaml --yes --out " + out;
  const RunResult r = run_shell(cmd);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("results in"), std::string::npos);
  EXPECT_NE(r.output.find("Earth field"), std::string::npos);
  for (const char* f : {"procedure.yaml", "lab.yaml", "campaign.log", "measurements.csv", "earth_field.json",
                        "dataset.csv", "calibration.json", "combine.json", "journal.jsonl", "run.json"}) {
    EXPECT_TRUE(fs::exists(out + "/" + f)) << f;
  }
  const RunResult again = run_shell(cmd);
  EXPECT_EQ(again.exit_code, 2) << again.output;
  EXPECT_NE(again.output.find("already exists"), std::string::npos) << again.output;
  const RunResult resume_done = run_shell(std::string(HELMCAL_BINARY) + " run " + HELMCAL_SOURCE_DIR +
                                "/procedures/quick-check.yaml --config " + HELMCAL_SOURCE_DIR +
                                "/tests/integration/sim-fast.yaml --yes --resume " + out);
  EXPECT_EQ(resume_done.exit_code, 2) << resume_done.output;
}

// sim-fast.yaml with the preset path made absolute and `edits` (from, to) applied, in `dir`.
fs::path write_fast_lab(const std::string& dir, const std::vector<std::pair<std::string, std::string>>& edits) {
  const fs::path source = fs::path(HELMCAL_SOURCE_DIR) / "tests/integration/sim-fast.yaml";
  std::ifstream in(source);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto all = edits;
  all.insert(all.begin(), {"register_map: ../../config/presets/", "register_map: " + std::string(HELMCAL_SOURCE_DIR) + "/config/presets/"});
  for (const auto& [a, b] : all) {
    const auto at = text.find(a);
    EXPECT_NE(at, std::string::npos) << a;
    if (at != std::string::npos) text.replace(at, a.size(), b);
  }
  const fs::path lab = fs::path(dir) / "lab.yaml";
  std::ofstream(lab) << text;
  return lab;
}

std::string run_quick_check(const fs::path& lab, const std::string& out, RunResult& r) {
  r = run_shell(std::string(HELMCAL_BINARY) + " run " + HELMCAL_SOURCE_DIR + "/procedures/quick-check.yaml --config " +
         lab.string() + " --yes --out " + out);
  std::ifstream log(out + "/campaign.log");
  return std::string((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
}

// The quick-check campaign with the supply over Modbus RTU: the simulated supply behind a
// pseudo-terminal (simulation.supply_link: rtu), the driver on the other end, the whole run.
TEST(RunCli, QuickCheckRunsWithTheSupplyOverModbusRtu) {
  const helmcal::test_support::TempDir dir_scratch("cli-rtu");
  const std::string dir = dir_scratch.path().string();
  const fs::path lab = write_fast_lab(dir, {{"  modbus_port: 0", "  supply_link: rtu\n  modbus_port: 0"}});
  RunResult r;
  const std::string campaign = run_quick_check(lab, dir + "/run", r);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir + "/run/calibration.json"));
  EXPECT_NE(campaign.find("Modbus RTU /dev/pts/"), std::string::npos) << "the supply was driven over RTU";
}

// A whole dry run through named links: each channel on its own link (three connections to the
// simulated supply, which the simulator points every link at), the watchdog on x's.
TEST(RunCli, QuickCheckRunsThroughNamedLinks) {
  const helmcal::test_support::TempDir dir_scratch("cli-links");
  const std::string dir = dir_scratch.path().string();
  const fs::path lab = write_fast_lab(
      dir, {{"  limits:\n    max_current_a: 3.0",
             "  links:\n    x: {type: tcp, port: 1502}\n    y: {type: tcp, port: 1503}\n    z: {type: tcp, port: 1504}\n"
             "  channels: {x: {link: x}, y: {link: y}, z: {link: z}}\n  limits:\n    max_current_a: 3.0"}});
  RunResult r;
  const std::string campaign = run_quick_check(lab, dir + "/run", r);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir + "/run/calibration.json"));
  for (const char* name : {"x: Modbus TCP", "y: Modbus TCP", "z: Modbus TCP"}) {
    EXPECT_NE(campaign.find(name), std::string::npos) << name << " in the supply's description:\n" << campaign.substr(0, 2000);
  }
}

}  // namespace
