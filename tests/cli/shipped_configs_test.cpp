// The shipped lab configs with the shipped procedures, as a new user meets them: each config
// validates with every procedure it is meant for, by the real executable; a config copied out
// of the repository still finds its register map (in the share folder the executable ships
// with), and one whose register map is nowhere says every absolute path it looked at.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "tests/support/subprocess.hpp"
#include "tests/support/temp_dir.hpp"
#include "tests/support/source_tree.hpp"
#include "tests/support/text_file.hpp"

namespace {

namespace fs = std::filesystem;
using helmcal::test_support::run_app;
using helmcal::test_support::TempDir;

using helmcal::test_support::kSource;

const std::vector<std::string> kAllProcedures = {"earth-field.yaml", "four-orientation.yaml", "paper-vector.yaml",
                                                 "quick-check.yaml", "skcube-preflight.yaml"};
// Procedures that name the sensors of a lab with several (their `sensors:`).
const std::vector<std::string> kTwoSensorProcedures = {"two-sensors.yaml"};
std::vector<std::string> with_two_sensor_procedures() {
  std::vector<std::string> all = kAllProcedures;
  all.insert(all.end(), kTwoSensorProcedures.begin(), kTwoSensorProcedures.end());
  return all;
}

// Which procedures each shipped config is meant for. Every lab runs every campaign: a config
// that could not would be a lab the procedures were not written for.
const std::map<std::string, std::vector<std::string>> kMeantFor = {
    {"example-riden-lab.yaml", kAllProcedures}, {"simulated.yaml", kAllProcedures},
    {"simulated-mounted.yaml", kAllProcedures}, {"simulated-relays.yaml", kAllProcedures},
    {"simulated-riden.yaml", kAllProcedures}, {"simulated-two-sensors.yaml", with_two_sensor_procedures()},
    {"simulated-drifting.yaml", kAllProcedures}, {"simulated-drifting-reference-monitor.yaml", kAllProcedures},
};

std::set<std::string> yaml_files_in(const fs::path& dir) {
  std::set<std::string> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file() && e.path().extension() == ".yaml") out.insert(e.path().filename().string());
  return out;
}

using helmcal::test_support::read_text;

TEST(ShippedConfigs, TheTableNamesEveryShippedConfigAndProcedure) {
  std::set<std::string> configs;
  for (const auto& [config, procedures] : kMeantFor) configs.insert(config);
  EXPECT_EQ(configs, yaml_files_in(kSource / "config")) << "a shipped config is missing from kMeantFor, or gone";
  const std::vector<std::string> all = with_two_sensor_procedures();
  const std::set<std::string> procedures(all.begin(), all.end());
  EXPECT_EQ(procedures, yaml_files_in(kSource / "procedures")) << "a shipped procedure is missing, or gone";
}

TEST(ShippedConfigs, EachValidatesWithEveryProcedureItIsMeantFor) {
  for (const auto& [config, procedures] : kMeantFor) {
    for (const std::string& procedure : procedures) {
      SCOPED_TRACE(config + " with " + procedure);
      const auto o = run_app("validate", (kSource / "procedures" / procedure).string() + " --config " +
                                             (kSource / "config" / config).string());
      EXPECT_EQ(o.exit_code, 0) << o.output;
      EXPECT_NE(o.output.find(": valid against "), std::string::npos) << o.output;
    }
  }
}

// The README's first step: copy the example and edit it. Its `register_map: presets/...` is not
// beside the copy; the share folder has it.
TEST(ShippedConfigs, ACopiedExampleFindsItsPresetInTheShareFolder) {
  TempDir dir("copied-config");
  fs::copy_file(kSource / "config/example-riden-lab.yaml", dir.path() / "my-lab.yaml");
  const auto o = run_app("validate", (kSource / "procedures/quick-check.yaml").string() + " --config " +
                                         (dir.path() / "my-lab.yaml").string());
  EXPECT_EQ(o.exit_code, 0) << o.output;
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"my-lab.yaml"}) << "validate wrote beside the config";
}

// A preset beside the config wins over the shipped one of the same name: the lab's own edit.
TEST(ShippedConfigs, APresetBesideTheConfigComesBeforeTheShareFolder) {
  TempDir dir("own-preset");
  fs::copy_file(kSource / "config/example-riden-lab.yaml", dir.path() / "my-lab.yaml");
  fs::create_directory(dir.path() / "presets");
  std::string preset = read_text(kSource / "config/presets/riden-rd6006.yaml");
  // The lab's own copy with a coarser readback: the tolerance check must see this one.
  const std::string from = "readback: {table: holding, address: 11, type: uint16, scale_a_per_count: 0.001}";
  ASSERT_NE(preset.find(from), std::string::npos);
  preset.replace(preset.find(from), from.size(),
                 "readback: {table: holding, address: 11, type: uint16, scale_a_per_count: 0.1}");
  std::ofstream(dir.path() / "presets/riden-rd6006.yaml") << preset;
  const auto o = run_app("validate", (kSource / "procedures/quick-check.yaml").string() + " --config " +
                                         (dir.path() / "my-lab.yaml").string());
  EXPECT_EQ(o.exit_code, 2) << o.output;
  EXPECT_NE(o.output.find("readback_tolerance_a"), std::string::npos) << o.output;
}

TEST(ShippedConfigs, AMissingPresetListsEveryAbsolutePathTried) {
  TempDir dir("missing-preset");
  std::string text = read_text(kSource / "config/example-riden-lab.yaml");
  const std::string from = "register_map: presets/riden-rd6006.yaml";
  ASSERT_NE(text.find(from), std::string::npos);
  text.replace(text.find(from), from.size(), "register_map: presets/riden-rd6666.yaml");
  std::ofstream(dir.path() / "my-lab.yaml") << text;
  const auto o = run_app("validate", (kSource / "procedures/quick-check.yaml").string() + " --config " +
                                         (dir.path() / "my-lab.yaml").string());
  EXPECT_EQ(o.exit_code, 2) << o.output;
  EXPECT_NE(o.output.find("my-lab.yaml:"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find((dir.path() / "presets/riden-rd6666.yaml").string()), std::string::npos) << o.output;
  // The share folder staged beside the built executable: build/src/share/helmcal/config/presets.
  const fs::path share = fs::path(HELMCAL_BINARY).parent_path().parent_path() / "share/helmcal/config/presets";
  EXPECT_NE(o.output.find((share.lexically_normal() / "riden-rd6666.yaml").string()), std::string::npos) << o.output;
}

}  // namespace
