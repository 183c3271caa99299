// Replays every saved fuzz input (fuzz/corpus/<target>/ and fuzz/regressions/<target>/) through
// the same target code libFuzzer runs, compiled here with the normal toolchain: a crash found
// once by scripts/fuzz.sh stays fixed in the ordinary suite (and under scripts/sanitize.sh).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>
#include <vector>

#include "fuzz/fuzz_target.hpp"

// The targets, each registering itself by name (fuzz/fuzz_target.hpp).
#include "fuzz/bridge_line_target.cpp"
#include "fuzz/dataset_csv_target.cpp"
#include "fuzz/hil_message_target.cpp"
#include "fuzz/lab_config_target.cpp"
#include "fuzz/procedure_target.cpp"
#include "fuzz/reference_line_target.cpp"
#include "fuzz/register_codec_target.cpp"

namespace {

namespace fs = std::filesystem;

std::vector<fs::path> inputs_of(const std::string& target) {
  std::vector<fs::path> files;
  for (const char* kind : {"corpus", "regressions"}) {
    const fs::path dir = fs::path(HELMCAL_SOURCE_DIR) / "fuzz" / kind / target;
    if (!fs::is_directory(dir)) continue;
    for (const auto& entry : fs::directory_iterator(dir))
      if (entry.is_regular_file() && entry.path().filename().string()[0] != '.') files.push_back(entry.path());
  }
  return files;
}

class FuzzReplay : public ::testing::TestWithParam<std::string> {};

TEST_P(FuzzReplay, EverySavedInputIsHandled) {
  const auto& targets = helmcal::fuzz::registry();
  const auto it = targets.find(GetParam());
  ASSERT_NE(it, targets.end()) << "target not registered: " << GetParam();
  const std::vector<fs::path> files = inputs_of(GetParam());
  // A seed corpus is part of every target: an empty one means the replay tests nothing.
  ASSERT_GE(files.size(), 3u) << "fuzz/corpus/" << GetParam() << "/ needs seed inputs";
  for (const fs::path& file : files) {
    std::ifstream in(file, std::ios::binary);
    const std::vector<char> bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    SCOPED_TRACE(file.string());
    EXPECT_NO_THROW(it->second(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()));
  }
}

const std::vector<std::string> kReplayedTargets = {"bridge_line", "reference_line", "register_codec",
                                                   "dataset_csv", "procedure", "lab_config", "hil_message"};

INSTANTIATE_TEST_SUITE_P(Targets, FuzzReplay, ::testing::ValuesIn(kReplayedTargets),
                         [](const ::testing::TestParamInfo<std::string>& info) { return info.param; });

TEST(FuzzReplay, EveryTargetIsReplayed) {
  // Every fuzz/<name>_target.cpp must be included above and listed in kReplayedTargets, or its
  // regressions would go unchecked: the three lists are one.
  std::set<std::string> files;
  for (const auto& entry : fs::directory_iterator(fs::path(HELMCAL_SOURCE_DIR) / "fuzz")) {
    const std::string name = entry.path().filename().string();
    const std::string suffix = "_target.cpp";
    if (name.size() > suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0)
      files.insert(name.substr(0, name.size() - suffix.size()));
  }
  std::set<std::string> registered;
  for (const auto& [name, run] : helmcal::fuzz::registry()) registered.insert(name);
  const std::set<std::string> replayed(kReplayedTargets.begin(), kReplayedTargets.end());
  EXPECT_FALSE(files.empty()) << "no fuzz/*_target.cpp found";
  EXPECT_EQ(registered, files) << "a target file not included here, or a registration under another name";
  EXPECT_EQ(replayed, registered) << "a registered target not replayed";
}

}  // namespace
