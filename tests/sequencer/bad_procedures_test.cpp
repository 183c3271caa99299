// The broken-procedure corpus: tests/data/procedures/bad/NAME.yaml, each with NAME.expected
// holding "line:column: message" that the loader (or the physics check) must report.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "common/error.hpp"
#include "sequencer/procedure.hpp"

namespace helmcal::sequencer {
namespace {

namespace fs = std::filesystem;

// The default simulated lab's limits (config/simulated.yaml): K = 40 I, 3 A, |E| <= 55 uT.
LabLimits simulated_limits() {
  LabLimits l;
  l.matrix_ut_per_a = Mat3::Identity() * 40.0;
  l.max_current_a = 3.0;
  l.earth_field_max_ut = 55.0;
  l.config_path = "config/simulated.yaml";
  return l;
}

std::string first_line(const fs::path& p) {
  std::ifstream in(p);
  std::string line;
  std::getline(in, line);
  return line;
}

TEST(BadProcedures, EachGivesItsFileLineColumnMessage) {
  const fs::path dir = fs::path(HELMCAL_SOURCE_DIR) / "tests/data/procedures/bad";
  int cases = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() != ".yaml") continue;
    ++cases;
    const std::string file = entry.path().string();
    ASSERT_TRUE(fs::exists(fs::path(file).replace_extension(".expected"))) << file << " has no .expected";
    const std::string expected = file + ":" + first_line(fs::path(file).replace_extension(".expected"));
    std::string got = "(no error)";
    try {
      check_physics(load_procedure(file), simulated_limits());
    } catch (const InputError& e) {
      got = e.what();
    }
    EXPECT_EQ(got.rfind(expected, 0), 0u) << "expected: " << expected << "\n     got: " << got;
  }
  EXPECT_GE(cases, 15);
}

TEST(BadProcedures, ShippedProceduresAreValidForTheSimulatedLab) {
  for (const char* name : {"skcube-preflight", "four-orientation", "earth-field", "quick-check"}) {
    const std::string file = std::string(HELMCAL_SOURCE_DIR) + "/procedures/" + name + ".yaml";
    EXPECT_NO_THROW(check_physics(load_procedure(file), simulated_limits())) << file;
  }
  const Procedure p = load_procedure(std::string(HELMCAL_SOURCE_DIR) + "/procedures/skcube-preflight.yaml");
  int sweeps = 0;
  for (const Step& s : p.steps) {
    if (const auto* sw = std::get_if<SweepStep>(&s.body)) {
      ++sweeps;
      EXPECT_EQ(sw->points, 200);
      EXPECT_EQ(sw->samples, 4);
      EXPECT_DOUBLE_EQ(sw->field_ut, 60.0);
    }
  }
  EXPECT_EQ(sweeps, 3);
}

TEST(BadProcedures, MissingFileNamesThePath) {
  try {
    load_procedure("/nonexistent/p.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/p.yaml"), std::string::npos);
  }
}

}  // namespace
}  // namespace helmcal::sequencer
