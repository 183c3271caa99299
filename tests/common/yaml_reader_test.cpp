// The one YAML field reader: each kind of refusal names file:line:column of the offending key or
// value, the dotted key, the unit its name carries, and what to write instead.
#include <gtest/gtest.h>

#include "common/yaml_reader.hpp"

namespace helmcal::yaml {
namespace {

// The message of the InputError `read` throws on the section parsed from `text`.
template <class Read>
std::string error_of(const std::string& text, Read read) {
  try {
    read(Section("lab.yaml", YAML::Load(text), "supply.limits"));
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(YamlReader, UnknownKeyPointsAtTheKeyAndListsTheAllowedOnes) {
  const std::string e = error_of("max_current_a: 3\nmax_curent_a: 4\n", [](const Section& s) {
    s.allow_only({"max_current_a", "max_slew_a_per_s"});
  });
  EXPECT_EQ(e, "lab.yaml:2:1: unknown key 'max_curent_a' in supply.limits; allowed: max_current_a, max_slew_a_per_s");
  const std::string top = error_of("x: 1\n", [](const Section& s) {
    Section(s.file(), s.node(), "", {});
  });
  EXPECT_EQ(top, "lab.yaml:1:1: unknown key 'x' in the top level; allowed: none");
}

TEST(YamlReader, NumbersMustBeFiniteAndTheMessageCarriesTheUnit) {
  EXPECT_EQ(error_of("max_current_a: three\n", [](const Section& s) { s.number("max_current_a"); }),
            "lab.yaml:1:16: supply.limits.max_current_a must be a finite number in A (got 'three')");
  EXPECT_EQ(error_of("max_current_a: .inf\n", [](const Section& s) { s.number("max_current_a"); }),
            "lab.yaml:1:16: supply.limits.max_current_a must be a finite number in A (got '.inf')");
  EXPECT_EQ(error_of("max_current_a: .nan\n", [](const Section& s) { s.number("max_current_a"); }),
            "lab.yaml:1:16: supply.limits.max_current_a must be a finite number in A (got '.nan')");
  EXPECT_EQ(error_of("gain: [1, 2]\n", [](const Section& s) { s.number("gain"); }),
            "lab.yaml:1:7: supply.limits.gain must be a finite number (got 'a list')");
}

TEST(YamlReader, RangesNameTheBoundAndTheValueWithItsUnit) {
  EXPECT_EQ(error_of("settle_s: -1\n", [](const Section& s) { s.non_negative("settle_s"); }),
            "lab.yaml:1:11: supply.limits.settle_s must not be negative (got -1 s)");
  EXPECT_EQ(error_of("field_ut: 0\n", [](const Section& s) { s.positive("field_ut"); }),
            "lab.yaml:1:11: supply.limits.field_ut must be greater than 0 (got 0 uT)");
  EXPECT_EQ(error_of("p: 1.5\n", [](const Section& s) { s.number_in("p", 0.0, 1.0); }),
            "lab.yaml:1:4: supply.limits.p must be 0..1 (got 1.5)");
  EXPECT_EQ(error_of("tick_ms: 0\n", [](const Section& s) { s.integer("tick_ms", 1, 100); }),
            "lab.yaml:1:10: supply.limits.tick_ms must be 1..100 ms (got 0)");
  EXPECT_EQ(error_of("points: 0\n", [](const Section& s) { s.integer("points", 1); }),
            "lab.yaml:1:9: supply.limits.points must be at least 1 (got 0)");
  EXPECT_EQ(error_of("points: many\n", [](const Section& s) { s.integer("points", 1); }),
            "lab.yaml:1:9: supply.limits.points must be a whole number (got 'many')");
  EXPECT_EQ(error_of("points: 2.5\n", [](const Section& s) { s.integer("points", 1); }),
            "lab.yaml:1:9: supply.limits.points must be a whole number (got '2.5')");
}

TEST(YamlReader, EnumsListTheirNames) {
  EXPECT_EQ(error_of("parity: X\n", [](const Section& s) { s.choice("parity", {"N", "E", "O"}); }),
            "lab.yaml:1:9: supply.limits.parity must be one of N, E, O (got 'X')");
  EXPECT_EQ(error_of("on: maybe\n", [](const Section& s) { s.boolean("on"); }),
            "lab.yaml:1:5: supply.limits.on must be true or false (got 'maybe')");
}

TEST(YamlReader, ListsPointAtTheOffendingItem) {
  EXPECT_EQ(error_of("offset_ut: [1, two, 3]\n", [](const Section& s) { s.triple("offset_ut"); }),
            "lab.yaml:1:16: supply.limits.offset_ut[1] must be a finite number in uT (got 'two')");
  EXPECT_EQ(error_of("v_ut: [[1, 2, 3], [1, 2]]\n", [](const Section& s) { s.triple_list("v_ut"); }),
            "lab.yaml:1:19: supply.limits.v_ut[1] must be a list of three numbers [x, y, z] in uT");
  EXPECT_EQ(error_of("k_ut_per_a: [[1, 0, 0], [0, 1]]\n", [](const Section& s) { s.matrix3("k_ut_per_a"); }),
            "lab.yaml:1:13: supply.limits.k_ut_per_a must be three rows [[kxx, kxy, kxz], [kyx, kyy, kyz], [kzx, kzy, "
            "kzz]] or a diagonal [kx, ky, kz] in uT/A");
}

TEST(YamlReader, AKeyWithNoValueIsRefusedNotTakenAsTheDefault) {
  EXPECT_EQ(error_of("a: 1\nmax_current_a:\n", [](const Section& s) { s.number("max_current_a"); }),
            "lab.yaml:2:1: supply.limits.max_current_a has no value: write a finite number in A");
  EXPECT_EQ(error_of("on: ~\n", [](const Section& s) { s.boolean("on"); }),
            "lab.yaml:1:1: supply.limits.on has no value: write true or false");
}

TEST(YamlReader, AbsentKeysKeepTheDefaultAndPresentOnesAreRead) {
  const Section s("lab.yaml", YAML::Load("max_current_a: 2.5\nretries: 3\nname: rd\nk: [1, 2, 3]\nm: [4, 5, 6]\n"),
                  "supply");
  double current_a = 1.0, slew_a_per_s = 7.0;
  int retries = 0;
  std::string name;
  s.read("max_current_a", current_a);
  s.read("max_slew_a_per_s", slew_a_per_s);
  s.read("retries", retries);
  s.read("name", name);
  EXPECT_DOUBLE_EQ(current_a, 2.5);
  EXPECT_DOUBLE_EQ(slew_a_per_s, 7.0);
  EXPECT_EQ(retries, 3);
  EXPECT_EQ(name, "rd");
  EXPECT_EQ(s.triple("k"), (Triple{1, 2, 3}));
  const auto diagonal = s.matrix3("m");
  ASSERT_TRUE(diagonal);
  EXPECT_EQ((*diagonal)[1], (Triple{0, 5, 0}));
  EXPECT_FALSE(s.number("absent"));
  // Reading through the section never inserts the key it looked for.
  EXPECT_FALSE(s.has("absent"));
  EXPECT_EQ(s.node().size(), 5u);
}

TEST(YamlReader, ANullSectionReadsAsEmptyAndANonMapIsRefused) {
  const Section empty("lab.yaml", YAML::Node(), "simulation");
  EXPECT_FALSE(empty.has("world"));
  EXPECT_FALSE(empty.child("world", {"x"}).has("x"));
  try {
    Section("lab.yaml", YAML::Load("a: 3").begin()->second, "simulation");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "lab.yaml:1:4: simulation must be a map of key: value (got 3)");
  }
}

TEST(YamlReader, FailPointsAtTheValueOrAtTheSectionWhenTheKeyIsAbsent) {
  const Section s("lab.yaml", YAML::Load("a: 1\nrate_hz: 9\n"), "sensor");
  try {
    s.fail("rate_hz", "must be one of 0.75 1.5 3 7.5 15 30 75");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "lab.yaml:2:10: sensor.rate_hz must be one of 0.75 1.5 3 7.5 15 30 75");
  }
  try {
    s.fail("path", "is missing");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "lab.yaml:1:1: sensor.path is missing");
  }
}

TEST(YamlReader, UnitsComeFromTheKeysName) {
  EXPECT_EQ(unit_of("settle_s"), "s");
  EXPECT_EQ(unit_of("late_ms"), "ms");
  EXPECT_EQ(unit_of("max_slew_a_per_s"), "A/s");
  EXPECT_EQ(unit_of("matrix_ut_per_a"), "uT/A");
  EXPECT_EQ(unit_of("current_a"), "A");
  EXPECT_EQ(unit_of("rate_hz"), "Hz");
  EXPECT_EQ(unit_of("stop_bits"), "");
  EXPECT_EQ(unit_of("points"), "");
}

TEST(YamlReader, SyntaxErrorsAreInputErrorsWithTheirPosition) {
  try {
    parse_text("a: [1, 2\n", "p.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("p.yaml:", 0), 0u) << e.what();
    EXPECT_NE(std::string(e.what()).find("not valid YAML"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_file("/nonexistent/lab.yaml", "the lab config", "check the path"), InputError);
}

}  // namespace
}  // namespace helmcal::yaml
