// The `simulation.world:` section: values read, defaults kept, mistakes located.
#include <gtest/gtest.h>

#include "common/error.hpp"
#include "hardware/sim/world_config.hpp"

namespace {

using namespace helmcal;

std::string world_error_of(const std::string& text) {
  try {
    sim::parse_world_config(YAML::Load(text), "lab.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(WorldConfig, ReadsEveryKey) {
  const auto c = sim::parse_world_config(YAML::Load(R"(
coil_matrix_ut_per_a: [[40.5, 0.2, -0.1], [0.3, 39.5, 0.1], [-0.2, 0.1, 41.0]]
earth_field_ut: [20.5, 1.0, 43.0]
coil_time_constant_s: 0.02
orientation: y180
)"),
                                         "lab.yaml");
  EXPECT_DOUBLE_EQ(c.coil_matrix_ut_per_a(0, 1), 0.2);
  EXPECT_DOUBLE_EQ(c.coil_matrix_ut_per_a(1, 0), 0.3);
  EXPECT_DOUBLE_EQ(c.coil_matrix_ut_per_a(2, 2), 41.0);
  EXPECT_DOUBLE_EQ(c.earth_field_ut(0), 20.5);
  EXPECT_DOUBLE_EQ(c.coil_time_constant_s, 0.02);
  EXPECT_EQ(c.orientation, hardware::Orientation::y180);
}

TEST(WorldConfig, DiagonalShorthandAndDefaults) {
  const auto c = sim::parse_world_config(YAML::Load("coil_matrix_ut_per_a: [38, 39, 40]"), "lab.yaml");
  EXPECT_DOUBLE_EQ(c.coil_matrix_ut_per_a(1, 1), 39.0);
  EXPECT_DOUBLE_EQ(c.coil_matrix_ut_per_a(0, 1), 0.0);
  EXPECT_TRUE(c.earth_field_ut.isApprox(sim::WorldConfig{}.earth_field_ut));
  const auto d = sim::parse_world_config(YAML::Node(), "lab.yaml");
  EXPECT_TRUE(d.coil_matrix_ut_per_a.isApprox(sim::WorldConfig{}.coil_matrix_ut_per_a));
}

TEST(WorldConfig, ErrorsNameFileLineColumnAndTheFix) {
  EXPECT_EQ(world_error_of("earth_field_ut: [1, 2, 3]\nearth_feld_ut: 4\n"),
            "lab.yaml:2:1: unknown key 'earth_feld_ut' in simulation.world; allowed: coil_matrix_ut_per_a, "
            "earth_field_ut, coil_time_constant_s, orientation, geometry");
  EXPECT_EQ(world_error_of("earth_field_ut: [1, two, 3]\n"),
            "lab.yaml:1:21: simulation.world.earth_field_ut[1] must be a finite number in uT (got 'two')");
  EXPECT_EQ(world_error_of("earth_field_ut: [1, 2]\n").rfind("lab.yaml:1:17: simulation.world.earth_field_ut must be a list of three", 0), 0u);
  EXPECT_EQ(world_error_of("orientation: z90\n"),
            "lab.yaml:1:14: simulation.world.orientation must be one of initial, z180, y180, x180 (got 'z90')");
  EXPECT_NE(world_error_of("coil_matrix_ut_per_a: [[1, 2, 3], [2, 4, 6], [0, 0, 1]]\n").find("singular"), std::string::npos);
  EXPECT_NE(world_error_of("coil_time_constant_s: -1\n").find("lab.yaml:1:23"), std::string::npos);
  EXPECT_NE(world_error_of("[1, 2]").find("must be a map"), std::string::npos);
}

}  // namespace
