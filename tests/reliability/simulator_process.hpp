#pragma once
// `helmcal simulate` as a process of its own, for the tests that drive it as another process
// would a real lab: the guardian, process faults, the per-axis Riden lab.
#include <gtest/gtest.h>

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <utility>

#include "support/eventually.hpp"
#include "support/shell.hpp"
#include "tests/support/subprocess.hpp"

namespace helmcal::reliability {

using test_support::BackgroundProcess;
using test_support::ExitStatus;
using test_support::read_text;
using test_support::TempDir;

// Starts `helmcal simulate --config SIM_CONFIG` in `dir`, writing dir/lab.yaml and
// dir/endpoints.json, and returns once it serves: both files are written whole (temp and rename),
// lab.yaml after endpoints.json, so once both exist every instrument is listening.
inline void start_simulate_process(const std::filesystem::path& dir, const std::filesystem::path& sim_config,
                                   std::unique_ptr<BackgroundProcess>& process, nlohmann::json& endpoints) {
  process = std::make_unique<BackgroundProcess>(
      std::vector<std::string>{HELMCAL_BINARY, "simulate", "--config", sim_config.string(), "--write-config",
                               (dir / "lab.yaml").string(), "--endpoints", (dir / "endpoints.json").string()},
      dir, dir / "simulate.log");
  ASSERT_TRUE(helmcal::testing::eventually(
      [&] { return std::filesystem::exists(dir / "endpoints.json") && std::filesystem::exists(dir / "lab.yaml"); },
      std::chrono::seconds(20)))
      << process->output();
  endpoints = nlohmann::json::parse(read_text(dir / "endpoints.json"));
}

// A shipped simulated lab config (config/NAME), its register map made an absolute path (the test
// writes the config elsewhere) and its instruments made fast: each sensor at 500 Hz (the lab's
// and the simulator's rate alike), the reference at 50 Hz, and 3 s to open each (a loaded
// machine starts the simulator slowly). A lab of several sensors (`sensors: {NAME: ...}`, each
// simulated under `simulation.sensors.NAME`) has every one of them made fast; only their rates
// change: their truth, noise, mounting and place stay as shipped.
inline YAML::Node fast_sim_config(const std::string& name, const std::string& preset) {
  YAML::Node doc = YAML::LoadFile(std::string(HELMCAL_SOURCE_DIR) + "/config/" + name);
  doc["supply"]["register_map"] = std::string(HELMCAL_SOURCE_DIR) + "/config/presets/" + preset;
  doc["reference"]["open_timeout_ms"] = 3000;
  doc["simulation"]["reference"]["rate_hz"] = 50;
  if (doc["sensors"]) {
    for (auto it = doc["sensors"].begin(); it != doc["sensors"].end(); ++it) {
      const std::string sensor = it->first.as<std::string>();
      it->second["open_timeout_ms"] = 3000;
      it->second["rate_hz"] = 500;
      doc["simulation"]["sensors"][sensor]["rate_hz"] = 500;
    }
  } else {
    doc["sensor"]["open_timeout_ms"] = 3000;
    doc["sensor"]["rate_hz"] = 500;
    doc["simulation"]["sensor"]["rate_hz"] = 500;
  }
  return doc;
}

inline void write_yaml(const std::filesystem::path& path, const YAML::Node& doc) {
  YAML::Emitter out;
  out << doc;
  std::ofstream(path) << out.c_str() << "\n";
}

// Holding 9 (I-SET) and 18 (output enable) of the simulated RD6006 on `device`, read by Debian's
// mbpoll in RTU mode, so that nothing of helmcal stands between the unit and the assertion.
inline std::pair<int, int> riden_iset_and_output(const std::string& device) {
  test_support::RunResult shell;
  const std::string out = (shell = test_support::run_shell(helmcal::testing::mbpoll_rtu(device, "-t 4 -r 9 -c 10"))).output;
  EXPECT_EQ(shell.exit_code, 0) << out;
  std::smatch m9, m18;
  const bool ok = std::regex_search(out, m9, std::regex(R"(\[9\]:\s*(\d+))")) &&
                  std::regex_search(out, m18, std::regex(R"(\[18\]:\s*(\d+))"));
  EXPECT_TRUE(ok) << out;
  return ok ? std::pair<int, int>{std::stoi(m9[1]), std::stoi(m18[1])} : std::pair<int, int>{-1, -1};
}

}  // namespace helmcal::reliability
