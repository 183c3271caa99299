// `helmcal validate` and `helmcal run` as a user calls them.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "tests/integration/sim_campaign.hpp"
#include "tests/support/temp_dir.hpp"
#include "tests/support/csv_rows.hpp"
#include "tests/support/subprocess.hpp"
#include "tests/support/text_file.hpp"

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

// The predicted campaign time follows the lab's request budget: the same procedure with its one
// link at 8 requests per second is predicted several times as long (each point's three setpoint
// writes, one readback read and one status read take 625 ms there).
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
  // "9.0 s" or "1 min 05 s", as duration_text writes it.
  const auto seconds = [&](const std::string& text) {
    const std::string line = predicted(text).substr(std::string("campaign time predicted ").size());
    double minutes = 0, secs = 0;
    if (line.find(" min ") != std::string::npos) {
      std::sscanf(line.c_str(), "%lf min %lf s", &minutes, &secs);
    } else {
      std::sscanf(line.c_str(), "%lf s", &secs);
    }
    return 60 * minutes + secs;
  };
  EXPECT_NE(predicted(f.output).find(" s (operator prompts excluded: 4)"), std::string::npos) << f.output;
  EXPECT_GT(seconds(f.output), 0.0) << f.output;
  EXPECT_GT(seconds(p.output), 4 * seconds(f.output)) << f.output << p.output;
}

// `validate --explain` says where that time goes, per step, on a shipped relay lab: each sweep's
// row, its requests per link and what they are for, and the relays' flips; without the flag, none.
TEST(RunCli, ValidateExplainSaysWhereThePredictedTimeGoes) {
  const std::string procedure = std::string(HELMCAL_SOURCE_DIR) + "/procedures/quick-check.yaml";
  const std::string lab = std::string(HELMCAL_SOURCE_DIR) + "/config/simulated-riden.yaml";
  const RunResult plain = run_shell(std::string(HELMCAL_BINARY) + " validate " + procedure + " --config " + lab);
  const RunResult explained =
      run_shell(std::string(HELMCAL_BINARY) + " validate " + procedure + " --config " + lab + " --explain");
  ASSERT_EQ(plain.exit_code, 0) << plain.output;
  ASSERT_EQ(explained.exit_code, 0) << explained.output;
  EXPECT_EQ(plain.output.find("where the time goes"), std::string::npos) << plain.output;
  EXPECT_NE(explained.output.find("where the time goes"), std::string::npos) << explained.output;
  // The same prediction either way.
  EXPECT_EQ(explained.output.substr(0, plain.output.size()), plain.output);
  for (const char* sweep : {"sweep initial", "sweep z180"}) {
    EXPECT_NE(explained.output.find(sweep), std::string::npos) << sweep << "\n" << explained.output;
  }
  EXPECT_NE(explained.output.find("requests per point: status "), std::string::npos) << explained.output;
  EXPECT_NE(explained.output.find("relay flips per point "), std::string::npos) << explained.output;
}

TEST(RunCli, QuickCheckRunsAndWritesTheRunFolderNeverOverwritingIt) {
  const helmcal::test_support::TempDir out_scratch("cli-run");
  const std::string out = out_scratch.path().string() + "/run";
  const std::string cmd = std::string(HELMCAL_BINARY) + " run " + HELMCAL_SOURCE_DIR +
                          "/procedures/quick-check.yaml --config " + HELMCAL_SOURCE_DIR +
                          "/tests/integration/sim-fast.yaml --yes --out " + out;
  const RunResult r = run_shell(cmd);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("(report.html, calibration.json, measurements.csv)"), std::string::npos) << r.output;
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
TEST(RunCli, AFailedRunsSummaryNamesOnlyTheFilesItsFolderHas) {
  // The sensor's stream stalled from the start: the check step fails before any point, so the
  // folder has no calibration.json and no report, and the summary must not send anyone to them.
  const helmcal::test_support::TempDir scratch("cli-run-failed");
  const std::string config = (scratch.path() / "stalled.yaml").string();
  std::string text = helmcal::test_support::read_text(std::string(HELMCAL_SOURCE_DIR) + "/tests/integration/sim-fast.yaml");
  const std::string healthy = "faults: {garbage_probability: 0, partial_probability: 0, stalled: false, unplugged: false, overflow: false}";
  const auto at = text.find(healthy);
  ASSERT_NE(at, std::string::npos) << "the sensor's faults line of sim-fast.yaml moved";
  text.replace(at, healthy.size(), "faults: {garbage_probability: 0, partial_probability: 0, stalled: true, unplugged: false, overflow: false}");
  // The copy lives elsewhere, so its preset is named by its absolute path.
  const std::string relative_presets = "../../config/presets/";
  const auto preset_at = text.find(relative_presets);
  ASSERT_NE(preset_at, std::string::npos);
  text.replace(preset_at, relative_presets.size(), std::string(HELMCAL_SOURCE_DIR) + "/config/presets/");
  helmcal::test_support::write_text(config, text);
  const std::string out = (scratch.path() / "run").string();
  const RunResult r = run_shell(std::string(HELMCAL_BINARY) + " run " + HELMCAL_SOURCE_DIR +
                                "/procedures/quick-check.yaml --config " + config + " --yes --out " + out);
  ASSERT_EQ(r.exit_code, 1) << r.output;
  const auto line_at = r.output.find("results in");
  ASSERT_NE(line_at, std::string::npos) << r.output;
  const std::string line = r.output.substr(line_at, r.output.find('\n', line_at) - line_at);
  EXPECT_FALSE(fs::exists(out + "/calibration.json"));
  EXPECT_EQ(line.find("calibration.json"), std::string::npos) << line;
  EXPECT_EQ(line.find("report.html"), std::string::npos) << line;
  EXPECT_NE(line.find(out), std::string::npos) << line;
}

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

// A procedure with a prompt the simulated operator does not answer (no orientation): run without
// --yes and with nothing at stdin, it aborts there, between its two sweeps.
constexpr const char* kPromptedProcedure = R"(metadata: {name: resume-cli}
steps:
  - check
  - earth_field: {current_a: 0.5, samples: 4, settle_s: 0.0, verify_ut: [[0, 0, 0]]}
  - prompt: {message: "Mount the satellite in its initial position", orientation: initial}
  - sweep: {orientation: initial, points: 6, samples: 1, settle_s: 0}
  - prompt: {message: "Check the cables"}
  - prompt: {message: "Turn the satellite 180 deg about z", orientation: z180}
  - sweep: {orientation: z180, points: 6, samples: 1, settle_s: 0}
)";


// sim-fast.yaml in `dir`/lab/ with its register map preset beside it under a name the share folder
// does not have: found only from that folder, as a lab's own preset is.
fs::path write_lab_with_own_preset(const fs::path& dir) {
  const fs::path lab_dir = dir / "lab";
  fs::create_directories(lab_dir / "presets");
  fs::copy_file(fs::path(HELMCAL_SOURCE_DIR) / "config/presets/simulated-supply.yaml",
                lab_dir / "presets/our-supply.yaml");
  std::string text = helmcal::test_support::read_text(fs::path(HELMCAL_SOURCE_DIR) / "tests/integration/sim-fast.yaml");
  const std::string from = "register_map: ../../config/presets/simulated-supply.yaml";
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos);
  if (at != std::string::npos) text.replace(at, from.size(), "register_map: presets/our-supply.yaml");
  std::ofstream(lab_dir / "lab.yaml") << text;
  return lab_dir / "lab.yaml";
}

// `helmcal run --resume DIR` alone continues a run as the full form does: the procedure and the lab
// config from the folder's copies, the config's relative preset from the original's folder, and
// run.json still naming the originals. The failure hint gives that short form.
TEST(RunCli, AResumeGivenOnlyTheFolderCompletesTheRunAsTheFullFormDoes) {
  const helmcal::test_support::TempDir scratch("cli-resume-short");
  const fs::path dir = scratch.path();
  const fs::path procedure = dir / "prompted.yaml";
  std::ofstream(procedure) << kPromptedProcedure;
  const fs::path lab = write_lab_with_own_preset(dir);
  const std::string run = std::string(HELMCAL_BINARY) + " run " + procedure.string() + " --config " + lab.string();
  const fs::path full = dir / "full";
  const fs::path alone = dir / "alone";
  for (const fs::path& out : {full, alone}) {
    const RunResult r = run_shell(run + " --out " + out.string() + " < /dev/null");
    ASSERT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("continue it with `helmcal run --resume " + out.string() + "`"), std::string::npos)
        << r.output;
    EXPECT_EQ(helmcal::test_support::csv_data_rows(out / "measurements.csv"), 6) << "aborted between the sweeps";
  }

  const RunResult by_full = run_shell(run + " --yes --resume " + full.string());
  ASSERT_EQ(by_full.exit_code, 0) << by_full.output;
  // The original edited after the run started: the copy is what the run resumes with, and its
  // preset, relative, is still found beside the original.
  std::ofstream(lab, std::ios::app) << "# edited after the run started\n";
  const RunResult by_folder = run_shell(std::string(HELMCAL_BINARY) + " run --yes --resume " + alone.string());
  ASSERT_EQ(by_folder.exit_code, 0) << by_folder.output;

  for (const fs::path& out : {full, alone}) {
    EXPECT_EQ(helmcal::test_support::csv_data_rows(out / "measurements.csv"), 12) << out;
    const nlohmann::json run_json = nlohmann::json::parse(helmcal::test_support::read_text(out / "run.json"));
    EXPECT_EQ(run_json.at("outcome"), "done") << out;
    EXPECT_EQ(run_json.at("procedure").at("path"), procedure.string()) << out;
    EXPECT_EQ(run_json.at("config").at("path"), lab.string()) << out;
  }
  EXPECT_EQ(helmcal::test_support::read_text(full / "procedure.yaml"), helmcal::test_support::read_text(alone / "procedure.yaml"));
  fs::remove_all(dir);
}

TEST(RunCli, AResumeFromTheFolderIsRefusedForAnotherProcedureOrAMissingCopy) {
  const helmcal::test_support::TempDir scratch("cli-resume-refused");
  const fs::path dir = scratch.path();
  const fs::path procedure = dir / "prompted.yaml";
  std::ofstream(procedure) << kPromptedProcedure;
  const fs::path out = dir / "run";
  const std::string lab = std::string(HELMCAL_SOURCE_DIR) + "/tests/integration/sim-fast.yaml";
  const RunResult aborted = run_shell(std::string(HELMCAL_BINARY) + " run " + procedure.string() + " --config " + lab +
                            " --out " + out.string() + " < /dev/null");
  ASSERT_EQ(aborted.exit_code, 1) << aborted.output;
  const std::string journal = helmcal::test_support::read_text(out / "journal.jsonl");

  const RunResult other = run_shell(std::string(HELMCAL_BINARY) + " run " + HELMCAL_SOURCE_DIR +
                          "/procedures/quick-check.yaml --yes --resume " + out.string());
  EXPECT_EQ(other.exit_code, 2) << other.output;
  EXPECT_NE(other.output.find("differs from the one this run started with"), std::string::npos) << other.output;
  EXPECT_EQ(helmcal::test_support::read_text(out / "journal.jsonl"), journal) << "a refused resume wrote to the run";

  for (const char* copy : {"procedure.yaml", "lab.yaml"}) {
    const fs::path broken = dir / (std::string("without-") + copy);
    fs::copy(out, broken, fs::copy_options::recursive);
    fs::remove(broken / copy);
    const RunResult r = run_shell(std::string(HELMCAL_BINARY) + " run --yes --resume " + broken.string());
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find("the run folder has no " + std::string(copy)), std::string::npos) << r.output;
    EXPECT_EQ(helmcal::test_support::read_text(broken / "journal.jsonl"), journal) << copy;
  }
  const RunResult nothing = run_shell(std::string(HELMCAL_BINARY) + " run --yes");
  EXPECT_EQ(nothing.exit_code, 2) << nothing.output;
  EXPECT_NE(nothing.output.find("--resume DIR"), std::string::npos) << nothing.output;
  fs::remove_all(dir);
}

// The guardian of a run resumed from its folder's copy reconnects with that copy: told the
// original (--config-origin), it finds the preset beside the original as the run did.
TEST(RunCli, TheGuardianOfARunResumedFromTheCopyFindsThePresetBesideTheOriginal) {
  const helmcal::test_support::TempDir scratch("cli-guard-origin");
  const fs::path dir = scratch.path();
  const fs::path lab = write_lab_with_own_preset(dir);
  fs::create_directories(dir / "run");
  fs::copy_file(lab, dir / "run/lab.yaml");
  const std::string guard = std::string(HELMCAL_BINARY) + " guard --config " + (dir / "run/lab.yaml").string() +
                            " --parent 1 < /dev/null --log ";
  const RunResult with_origin = run_shell(guard + (dir / "with.log").string() + " --config-origin " + lab.string());
  EXPECT_EQ(with_origin.exit_code, 0) << with_origin.output << helmcal::test_support::read_text(dir / "with.log");
  EXPECT_NE(helmcal::test_support::read_text(dir / "with.log").find("made safe"), std::string::npos) << helmcal::test_support::read_text(dir / "with.log");
  // Without it the copy alone cannot be opened: the test would pass without the origin otherwise.
  const RunResult without = run_shell(guard + (dir / "without.log").string());
  EXPECT_EQ(without.exit_code, 1) << without.output;
  EXPECT_NE(helmcal::test_support::read_text(dir / "without.log").find("preset 'presets/our-supply.yaml' not found"), std::string::npos)
      << helmcal::test_support::read_text(dir / "without.log");
  fs::remove_all(dir);
}

}  // namespace
