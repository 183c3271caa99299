// The files the engine really writes (a whole campaign against the in-test fake lab) have exactly
// the golden keys and read back through their types; the report reads the folder without a note.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <memory>

#include "golden_keys.hpp"
#include "key_paths.hpp"
#include "report/run_view.hpp"
#include "runfolder/cage_file.hpp"
#include "runfolder/calibration_file.hpp"
#include "runfolder/dataset_file.hpp"
#include "sequencer/engine.hpp"
#include "sequencer/journal.hpp"
#include "sequencer/fake_campaign.hpp"

namespace helmcal::runfolder {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

class EngineWrites : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    campaign_ = std::make_unique<helmcal::test::FakeCampaign>(
        "runfolder", "metadata: {name: runfolder-test, satellite: skCUBE, sensor: HMC5883L, operator: T. K.}");
    dir_ = campaign_->dir;
    outcome_ = campaign_->run().outcome;
  }
  static void TearDownTestSuite() { campaign_.reset(); }

  static json file(const char* name) {
    std::ifstream in(fs::path(dir_) / name);
    return json::parse(in);
  }

  static std::unique_ptr<helmcal::test::FakeCampaign> campaign_;
  static std::string dir_;
  static sequencer::RunState outcome_;
};

std::unique_ptr<helmcal::test::FakeCampaign> EngineWrites::campaign_;
std::string EngineWrites::dir_;
sequencer::RunState EngineWrites::outcome_ = sequencer::RunState::idle;

TEST_F(EngineWrites, EarthFieldJsonHasTheGoldenKeysAndReadsBack) {
  ASSERT_EQ(outcome_, sequencer::RunState::done);
  const json j = file(EarthFieldFile::kFileName);
  EXPECT_EQ(test::key_paths(j), test::kEarthFieldKeys);
  const EarthFieldFile f = j.get<EarthFieldFile>();
  EXPECT_EQ(f.reversals.size(), 6u);
  EXPECT_EQ(f.verification.size(), 2u);
}

TEST_F(EngineWrites, CageJsonHasTheGoldenKeysAndTheEarthFieldStepsEstimate) {
  ASSERT_EQ(outcome_, sequencer::RunState::done);
  const json j = file(CageFile::kFileName);
  EXPECT_EQ(test::key_paths(j), test::kCageKeys);
  const CageFile cage = j.get<CageFile>();
  const EarthFieldFile earth = file(EarthFieldFile::kFileName).get<EarthFieldFile>();
  EXPECT_EQ(cage.earth_field_ut, earth.earth_field_ut);
  EXPECT_EQ(cage.coil_matrix_ut_per_a, earth.coil_matrix_ut_per_a);
  EXPECT_EQ(cage.time, earth.time);
  EXPECT_EQ(cage.lab_config_hash, sequencer::text_hash("lab: fake"));
  EXPECT_GE(cage.coil_matrix_sigma_ut_per_a.minCoeff(), 0.0);
}

TEST_F(EngineWrites, CombineJsonHasTheGoldenKeysAndReadsBack) {
  ASSERT_EQ(outcome_, sequencer::RunState::done);
  const json j = file(CombineFile::kFileName);
  // Every fit succeeded, so no method has an "error".
  test::Keys expected = test::kCombineKeys;
  std::erase(expected, "methods[].error");
  EXPECT_EQ(test::key_paths(j), expected);
  const CombineFile f = j.get<CombineFile>();
  EXPECT_EQ(f.used_for_dataset, "four_orientation_average");
  EXPECT_EQ(f.methods.size(), 3u);
}

TEST_F(EngineWrites, RunJsonHasTheGoldenKeysAndReadsBack) {
  ASSERT_EQ(outcome_, sequencer::RunState::done);
  const json j = file(RunFile::kFileName);
  EXPECT_EQ(test::key_paths(j), test::kRunKeys);
  const RunFile f = j.get<RunFile>();
  EXPECT_EQ(f.outcome, "done");
  EXPECT_EQ(f.metadata.operator_name, "T. K.");
  EXPECT_EQ(f.instruments.size(), 3u);
  EXPECT_TRUE(f.simulated);
}

TEST_F(EngineWrites, SelfTestJsonHasTheGoldenKeysAndReadsBack) {
  ASSERT_EQ(outcome_, sequencer::RunState::done);
  const json j = file(SelfTestFile::kFileName);
  EXPECT_EQ(test::key_paths(j), test::kSelfTestKeys);
  EXPECT_TRUE(j.get<SelfTestFile>().passed);
}

// dataset.csv as `helmcal calibrate` and real run folders have it: point,x,y,z,bx,by,bz, every row
// with its applied field; calibration.json beside it reads back through the same type.
TEST_F(EngineWrites, DatasetCsvHasTheRunsColumnsAndCalibrationJsonReadsBack) {
  ASSERT_EQ(outcome_, sequencer::RunState::done);
  std::ifstream in(fs::path(dir_) / DatasetFile::kFileName);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "point,x,y,z,bx,by,bz");
  const auto samples = read_dataset((fs::path(dir_) / DatasetFile::kFileName).string());
  ASSERT_FALSE(samples.empty());
  for (const auto& s : samples) EXPECT_TRUE(s.applied_ut.has_value());
  const auto cal = read_calibration_json((fs::path(dir_) / CalibrationFile::kFileName).string());
  EXPECT_GT(cal.samples_used, 0);
}

TEST_F(EngineWrites, TheReportReadsEveryFileWithoutANote) {
  ASSERT_EQ(outcome_, sequencer::RunState::done);
  const report::RunView v = report::load_run_view(dir_);
  EXPECT_TRUE(v.notes.empty()) << v.notes.front();
  EXPECT_TRUE(v.run);
  EXPECT_TRUE(v.earth_field);
  EXPECT_TRUE(v.combine);
  EXPECT_TRUE(v.self_test);
  EXPECT_TRUE(v.calibration);
}

}  // namespace
}  // namespace helmcal::runfolder
