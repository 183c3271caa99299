// The playback step against the in-test fake lab: rows on disk, safety, resume.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "runfolder/calibration_file.hpp"
#include "runfolder/playback_file.hpp"
#include "sequencer/engine.hpp"
#include "sequencer/fake_campaign.hpp"
#include "sequencer/playback_calibration.hpp"

namespace helmcal::sequencer {
namespace {

using Bench = test::FakeCampaign;

std::vector<std::string> lines_of(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

// Five updates 50 ms apart; the procedure plays them after the Earth-field estimate.
void use_playback(Bench& b, const std::string& extra = "") {
  const std::string profile = b.dir + "/profile.csv";
  std::ofstream(profile) << "# test\nt_s,bx_ut,by_ut,bz_ut\n0,0,0,0\n0.05,5,0,0\n0.1,5,5,0\n0.15,0,5,5\n0.2,0,0,0\n";
  b.procedure = parse_procedure(
      "metadata: {name: playback-test}\nsteps:\n  - check\n"
      "  - earth_field: {current_a: 0.5, samples: 2, settle_s: 0, verify_ut: [[0, 0, 0]], max_error_ut: 0.01}\n"
      "  - playback: {profile: \"" + profile + "\", ambient_samples: 2" + extra + "}\n",
      "playback-test.yaml");
}

TEST(Playback, RecordsOneRowPerUpdateAndEndsSafe) {
  Bench b("playback");
  use_playback(b);
  const RunSummary s = b.run();
  ASSERT_EQ(s.outcome, RunState::done) << s.reason;
  EXPECT_FALSE(b.world.outputs_on);
  EXPECT_TRUE(b.world.current_a.isZero());
  const std::vector<std::string> rows = lines_of(b.dir + "/playback.csv");
  ASSERT_EQ(rows.size(), 6u);
  EXPECT_EQ(rows[0].rfind("update,t_scheduled_s,t_actual_s,target_x_ut,target_y_ut,target_z_ut,set_x_a,set_y_a,"
                          "set_z_a,readback_x_a,readback_y_a,readback_z_a,reference_t_s,reference_x_ut,reference_y_ut,"
                          "reference_z_ut,sensor_t_s,sensor_x_ut,sensor_y_ut,sensor_z_ut",
                          0),
            0u);
  EXPECT_EQ(rows[2].rfind("1,0.050000,", 0), 0u) << rows[2];
  EXPECT_GE(lines_of(b.dir + "/playback_samples.csv").size(), 6u);
  std::ifstream json(b.dir + "/playback.json");
  const auto j = nlohmann::json::parse(json);
  EXPECT_EQ(j["updates"], 5);
  // The fake reference reads the field the coils make (plus its offset, which E_hat absorbs).
  EXPECT_LT(j["tracking_rms_ut"].get<double>(), 1e-6);
  EXPECT_LT(j["ambient_drift_norm_ut"].get<double>(), 1e-9);
}

// A sensor that sends one sample per update and then nothing: the reads between updates must
// give up by the next update's time (they used to wait the full sample timeout, 2 s, past it) and
// a quiet stream between updates is not a fault.
TEST(Playback, ReadsBetweenUpdatesWaitNoLongerThanTheTimeLeftBeforeTheNextUpdate) {
  Bench b("playback-stall");
  use_playback(b);
  const RunSummary s = b.run(false, [&](int step, long update) {
    if (step == 2 && update == 0) b.sensor.stall_between_updates = true;
  });
  ASSERT_EQ(s.outcome, RunState::done) << s.reason;
  EXPECT_EQ(lines_of(b.dir + "/playback.csv").size(), 1u + 5u);
  EXPECT_GT(b.sensor.longest_stalled_read_ms, 0);
  // The updates are 50 ms apart: no read between them may be given longer.
  EXPECT_LE(b.sensor.longest_stalled_read_ms, 50);
  EXPECT_TRUE(b.world.current_a.isZero());
}

TEST(Playback, AbortLeavesCoilsAtZeroAndResumeContinuesFromTheFirstUpdateNotOnDisk) {
  Bench b("playback-resume");
  use_playback(b, ", loop: 2");
  const RunSummary first = b.run(false, [&](int step, long update) {
    if (step == 2 && update == 6) b.irq.request_abort();
  });
  ASSERT_EQ(first.outcome, RunState::aborted);
  EXPECT_FALSE(b.world.outputs_on);
  EXPECT_TRUE(b.world.current_a.isZero());
  EXPECT_EQ(lines_of(b.dir + "/playback.csv").size(), 1u + 7u);
  // A crash mid-append leaves a cut row: resume drops it and plays that update again.
  std::ofstream(b.dir + "/playback.csv", std::ios::app) << "7,0.2";
  const RunSummary second = b.resume();
  ASSERT_EQ(second.outcome, RunState::done) << second.reason;
  const std::vector<std::string> rows = lines_of(b.dir + "/playback.csv");
  ASSERT_EQ(rows.size(), 1u + 10u);
  std::multiset<long> updates;
  for (std::size_t i = 1; i < rows.size(); ++i) updates.insert(std::stol(rows[i].substr(0, rows[i].find(','))));
  for (long u = 0; u < 10; ++u) EXPECT_EQ(updates.count(u), 1u) << "update " << u;
  EXPECT_FALSE(b.world.outputs_on);
}


// A calibration.json whose scalar model is `k` at 60 uT (the fake sensor's Table I scale).
std::string write_calibration(const std::string& dir, const calibration::Constants& k, bool accepted = true) {
  calibration::CalibrationReport r;
  r.field_ut = 60.0;
  r.fit.constants = k;
  r.verdict.accepted = accepted;
  if (!accepted) r.verdict.reasons.push_back("test: rejected");
  const std::string path = dir + "/calibration.json";
  runfolder::write_calibration_json(path, r);
  return path;
}

std::vector<std::string> fields_of(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream in(line);
  std::string f;
  while (std::getline(in, f, ',')) out.push_back(f);
  return out;
}

// The fake sensor distorts the field it sees by Table I; corrected with Table I it reads the field
// at the centre exactly. That field is the target minus the reference's offset (E_hat holds E +
// the offset, so the compensation leaves the offset out): the check must show exactly that offset
// as the error, and a calibration that corrects nothing (identity) must show far more.
TEST(PlaybackCalibrationCheck, CorrectedSensorAgainstTheTargetShowsWhatTheCalibrationLeaves) {
  Bench b("playback-calcheck");
  const std::string cal = write_calibration(b.dir, calibration::Constants::paper_table1());
  use_playback(b, ", calibration: \"" + cal + "\"");
  const RunSummary s = b.run();
  ASSERT_EQ(s.outcome, RunState::done) << s.reason;
  const std::vector<std::string> rows = lines_of(b.dir + "/playback.csv");
  ASSERT_EQ(rows.size(), 6u);
  EXPECT_NE(rows[0].find("profile_line,scalar_x_ut,scalar_y_ut,scalar_z_ut,scalar_error_x_ut,scalar_error_y_ut,"
                         "scalar_error_z_ut"),
            std::string::npos)
      << rows[0];
  const Vec3 offset(0.2, -0.15, 0.1);  // fake_campaign.hpp's reference offset
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const std::vector<std::string> f = fields_of(rows[i]);
    ASSERT_EQ(f.size(), 22u + 6u) << rows[i];
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(std::stod(f[25 + a]), -offset(a), 1e-4) << rows[i];
  }
  std::ifstream json(b.dir + "/playback.json");
  const auto file = nlohmann::json::parse(json).get<runfolder::PlaybackFile>();
  ASSERT_TRUE(file.calibration_check);
  EXPECT_EQ(file.calibration_check->file, cal);
  ASSERT_EQ(file.calibration_check->methods.size(), 1u);
  const auto& m = file.calibration_check->methods[0];
  EXPECT_EQ(m.method, "scalar");
  EXPECT_EQ(m.updates, 5);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(m.rms_ut(a), std::abs(offset(a)), 1e-4);
  EXPECT_NEAR(m.rms_norm_ut, offset.norm(), 1e-4);

  Bench raw("playback-calcheck-identity");
  const std::string identity = write_calibration(raw.dir, calibration::Constants::identity());
  use_playback(raw, ", calibration: \"" + identity + "\"");
  ASSERT_EQ(raw.run().outcome, RunState::done);
  std::ifstream raw_json(raw.dir + "/playback.json");
  const auto raw_file = nlohmann::json::parse(raw_json).get<runfolder::PlaybackFile>();
  EXPECT_GT(raw_file.calibration_check->methods[0].rms_norm_ut, 10.0 * offset.norm());
}

TEST(PlaybackCalibrationCheck, AMissingCorruptOrRejectedCalibrationIsBadInputBeforeAnythingMoves) {
  Bench b("playback-calcheck-bad");
  EXPECT_THROW(read_playback_calibration(b.dir + "/none.json"), InputError);
  std::ofstream(b.dir + "/corrupt.json") << "{\"field_ut\": 60, \"constants\": ";
  EXPECT_THROW(read_playback_calibration(b.dir + "/corrupt.json"), InputError);
  const std::string rejected = write_calibration(b.dir, calibration::Constants::paper_table1(), false);
  try {
    read_playback_calibration(rejected);
    ADD_FAILURE() << "a rejected calibration was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("REJECTED"), std::string::npos) << e.what();
  }
  // The procedure check (validate, run, play) refuses it too, before any hardware is opened.
  use_playback(b, ", calibration: \"" + rejected + "\"");
  LabLimits limits;
  limits.max_current_a = 10.0;
  EXPECT_THROW(check_physics(b.procedure, limits), InputError);
}

}  // namespace
}  // namespace helmcal::sequencer
