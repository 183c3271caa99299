// The step table made from StepBody: every step has a unique name, its parser makes its own type,
// the names in messages come from it, and docs/procedures.md documents each one.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "sequencer/step_registry.hpp"

namespace helmcal::sequencer {
namespace {

TEST(StepRegistry, EachParserMakesItsOwnStepType) {
  // The keys a step cannot go without; every other step parses from its bare name.
  const std::map<std::string, std::string> required{{"prompt", "{message: mount it}"}, {"wait", "{duration_s: 1}"},
                                                {"playback", "{profile: p.csv}"}};
  for (std::size_t i = 0; i < kStepTable.size(); ++i) {
    const StepKind& k = kStepTable[i];
    SCOPED_TRACE(std::string(k.name));
    const std::string name(k.name);
    const YAML::Node params = required.count(name) ? YAML::Load(required.at(name)) : YAML::Node();
    const StepBody body = k.parse(StepInput{"p.yaml", params, YAML::Node(), k.name});
    EXPECT_EQ(body.index(), i);
    const Step step{"p.yaml:1:1", body};
    EXPECT_EQ(step.kind(), name);
  }
}

TEST(StepRegistry, MessagesListEveryStepInOrder) {
  EXPECT_EQ(step_names(), "check, earth_field, prompt, sweep, self_test, combine, calibrate, zero, wait, playback");
}

TEST(StepRegistry, EveryStepIsDocumented) {
  std::ifstream in(std::filesystem::path(HELMCAL_SOURCE_DIR) / "docs/procedures.md");
  std::stringstream text;
  text << in.rdbuf();
  for (const StepKind& k : kStepTable) {
    EXPECT_NE(text.str().find("**`" + std::string(k.name) + "`**"), std::string::npos)
        << "docs/procedures.md has no paragraph for step '" << k.name << "'";
  }
}

TEST(StepRegistry, ParsersRefuseKeysOfOtherSteps) {
  try {
    (void)kStepTable[0].parse(StepInput{"p.yaml", YAML::Load("{points: 3}"), YAML::Node(), kStepTable[0].name});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown key 'points' in check; allowed: none"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace helmcal::sequencer
