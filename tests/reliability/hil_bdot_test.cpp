// examples/hil_bdot.py (docs/hil.md) as its own process, through the protocol against `helmcal hil`
// on the simulated lab served by `helmcal simulate`.
#include <gtest/gtest.h>
#include <signal.h>

#include "hardware/lab_config.hpp"
#include "runfolder/hil_rows_file.hpp"
#include "tests/reliability/hil_rig.hpp"

namespace hil_bdot_test {

using namespace helmcal;
using namespace helmcal::reliability;
namespace fs = std::filesystem;
using nlohmann::json;

// examples/hil_bdot.py as its own process, through the protocol: a 1U CubeSat tumbling at
// 10 deg/s is brought below 1 deg/s by B-dot from the simulated magnetometer's readings, with no
// field refused and every current within the supply's limit.
TEST_F(HilProcess, TheBdotExampleDetumblesTheSatelliteThroughTheCage) {
  ASSERT_NO_FATAL_FAILURE(start_hil());
  const std::string command = "python3 " + std::string(HELMCAL_SOURCE_DIR) + "/examples/hil_bdot.py " +
                              endpoint.host + ":" + std::to_string(endpoint.port) + " " + endpoint.token +
                              " --rate-hz 20 --duration-s 50";
  test_support::BackgroundProcess bdot({"/bin/sh", "-c", command}, dir.path(), dir.path() / "bdot.log");
  const test_support::ExitStatus st = bdot.wait(120s);
  const std::string out = bdot.output();
  EXPECT_EQ(st.code, 0) << out;
  const auto last = out.rfind("{\"outcome\"");
  ASSERT_NE(last, std::string::npos) << out;
  const json result = json::parse(out.substr(last, out.find('\n', last) - last));
  EXPECT_EQ(result.at("outcome"), "detumbled") << out;
  EXPECT_LT(result.at("rate_deg_s").get<double>(), 1.0) << out;
  EXPECT_EQ(result.at("refused"), 0) << out;
  std::cout << "[ figure   ] B-dot: " << result.dump() << "\n";  // for docs/hil.md

  hil->signal(SIGTERM);
  EXPECT_EQ(hil->wait(30s).code, 0) << hil->output();
  const auto config = hardware::load_lab_config((dir.path() / "lab.yaml").string());
  const runfolder::HilRows rows = runfolder::read_hil_rows((run_dir / "hil.csv").string());
  EXPECT_TRUE(rows.bad_row.empty()) << rows.bad_row;
  ASSERT_GT(rows.rows.size(), 10u);
  for (const runfolder::HilRow& r : rows.rows) {
    EXPECT_EQ(r.result, "applied") << r.id;
    EXPECT_LE(r.set_a.cwiseAbs().maxCoeff(), config.supply.limits.max_current_a) << r.id;
  }
  EXPECT_TRUE(fs::exists(run_dir / "hil.json"));
}

}  // namespace hil_bdot_test
