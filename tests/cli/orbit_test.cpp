// `helmcal orbit` as an operator runs it: the real executable in a subprocess.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/subprocess.hpp"
#include "tests/support/temp_dir.hpp"

namespace helmcal {
namespace {

namespace fs = std::filesystem;

using Outcome = test_support::RunResult;

Outcome run_orbit(const std::string& args) { return test_support::run_app("orbit", args); }

std::vector<std::string> data_lines(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] != '#') lines.push_back(line);
  }
  return lines;
}

constexpr const char* kVanguard =
    "VANGUARD 1\n"
    "1 00005U 58002B   00179.78495062  .00000023  00000-0  28098-4 0  4753\n"
    "2 00005  34.2682 348.7242 1859667 331.7664  19.3264 10.82419157413667\n";

TEST(OrbitCli, WritesTheProfileColumnsFromATle) {
  test_support::TempDir dir("orbit-cli");
  std::ofstream(dir.path() / "sat.tle") << kVanguard;
  const fs::path out = dir.path() / "orbit.csv";
  const Outcome o = run_orbit("--tle " + (dir.path() / "sat.tle").string() +
                              " --start 2000-06-27T19:00:00Z --duration-s 60 --step-s 0.5 --attitude lvlh --out " +
                              out.string());
  ASSERT_EQ(o.exit_code, 0) << o.output;
  const std::vector<std::string> lines = data_lines(out);
  ASSERT_EQ(lines.size(), 1u + 121u);
  EXPECT_EQ(lines[0], "t_s,time_utc,lat_deg,lon_deg,alt_km,b_north_ut,b_east_ut,b_down_ut,bx_ut,by_ut,bz_ut");
  EXPECT_EQ(lines[1].substr(0, 31), "0.000,2000-06-27T19:00:00.000Z,");
  EXPECT_EQ(lines.back().substr(0, 32), "60.000,2000-06-27T19:01:00.000Z,");
  std::stringstream row(lines[1]);
  std::string field;
  int fields = 0;
  while (std::getline(row, field, ',')) ++fields;
  EXPECT_EQ(fields, 11);
}

TEST(OrbitCli, BadInputExitsTwoAndWritesNothing) {
  test_support::TempDir dir("orbit-cli");
  const fs::path out = dir.path() / "orbit.csv";
  const std::string tail = " --start 2026-01-01T00:00:00Z --duration-s 10 --step-s 1 --out " + out.string();
  struct Case {
    std::string args, says;
  };
  std::ofstream(dir.path() / "molniya.tle")
      << "1 08195U 75081A   06176.33215444  .00000099  00000-0  11873-3 0   813\n"
         "2 08195  64.1586 279.0717 6877146 264.7651  20.2257  2.00491383225656\n";
  const std::vector<Case> cases = {
      {"--kepler 6878,0.001,97.4 --epoch 2026-01-01T00:00:00Z" + tail, "give six"},
      {"--kepler 6000,0,97.4,0,0,0 --epoch 2026-01-01T00:00:00Z" + tail, "inside the Earth"},
      {"--kepler 6878,0,97.4,0,0,0" + tail, "--epoch"},
      {"--tle " + (dir.path() / "none.tle").string() + tail, "cannot open"},
      {"--tle " + (dir.path() / "molniya.tle").string() + tail, "deep-space"},
      {"--kepler 6878,0,97.4,0,0,0 --epoch 2026-01-01T00:00:00Z --start 2040-01-01T00:00:00Z --duration-s 1 "
       "--step-s 1 --out " + out.string(),
       "IGRF-14 covers"},
      {"--kepler 6878,0,97.4,0,0,0 --epoch 2026-01-01T00:00:00Z --attitude sun" + tail, "inertial or lvlh"},
  };
  for (const Case& c : cases) {
    const Outcome o = run_orbit(c.args);
    EXPECT_EQ(o.exit_code, 2) << c.args << "\n" << o.output;
    EXPECT_NE(o.output.find(c.says), std::string::npos) << c.args << "\n" << o.output;
    EXPECT_FALSE(fs::exists(out)) << c.args;
  }
}

}  // namespace
}  // namespace helmcal
