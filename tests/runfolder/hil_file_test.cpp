// hil.csv and hil.json (docs/hil.md): the columns and keys scripts and the report read, a row and
// the summary written and read back, a refused set's nan, an id that cannot break the CSV.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "runfolder/hil_file.hpp"
#include "runfolder/hil_rows_file.hpp"
#include "support/temp_dir.hpp"

namespace hil_file_test {

using namespace helmcal::runfolder;
namespace fs = std::filesystem;
using Vec3 = Eigen::Vector3d;

HilRow applied_row() {
  HilRow r;
  r.client = 2;
  r.id = "step-17";
  r.client_t_s = 0.68;
  r.received_t_s = 12.5;
  r.applied_t_s = 12.5015;
  r.result = HilRowsFile::kApplied;
  r.field_ut = Vec3(30.5, -12.25, 40.0);
  r.set_a = Vec3(0.125, -0.5, 0.75);
  r.read_a = Vec3(0.125, -0.5, 0.75);
  r.reference_t_s = 12.52;
  r.reference_ut = Vec3(30.5, -12.25, 40.03125);
  r.sensor_t_s = 12.53;
  r.sensor_ut = Vec3(33.5, -11.0, 40.0);
  r.held_until_t_s = 12.54;
  r.written_t_s = 12.501;
  return r;
}

TEST(HilRowsFile, GoldenColumns) {
  EXPECT_EQ(std::string(HilRowsFile::kFileName), "hil.csv");
  EXPECT_EQ(hil_rows_header(),
            "client,id,client_t_s,received_t_s,applied_t_s,result,field_x_ut,field_y_ut,field_z_ut,set_x_a,set_y_a,"
            "set_z_a,read_x_a,read_y_a,read_z_a,reference_t_s,reference_x_ut,reference_y_ut,reference_z_ut,"
            "sensor_t_s,sensor_x_ut,sensor_y_ut,sensor_z_ut,held_until_t_s,written_t_s\n");
}

TEST(HilRowsFile, AFileWrittenBeforeTheWriteTimeColumnStillReads) {
  helmcal::test_support::TempDir dir("hil-rows-older");
  const fs::path p = dir.path() / HilRowsFile::kFileName;
  const std::string header = hil_rows_header();
  const std::string row = to_csv(applied_row());
  std::ofstream(p) << header.substr(0, header.rfind(",written_t_s")) << "\n" << row.substr(0, row.rfind(',')) << "\n";
  const HilRows back = read_hil_rows(p.string());
  EXPECT_TRUE(back.bad_row.empty()) << back.bad_row;
  ASSERT_EQ(back.rows.size(), 1u);
  EXPECT_DOUBLE_EQ(back.rows[0].held_until_t_s, applied_row().held_until_t_s);
  EXPECT_TRUE(std::isnan(back.rows[0].written_t_s));
}

TEST(HilRowsFile, RowsReadBackAndARefusedSetIsNan) {
  helmcal::test_support::TempDir dir("hil-rows");
  const fs::path p = dir.path() / HilRowsFile::kFileName;
  HilRow refused = applied_row();
  refused.id = "bad,id\n\"x\"";
  refused.result = "out_of_reach";
  refused.applied_t_s = refused.held_until_t_s = refused.reference_t_s = refused.sensor_t_s = std::nan("");
  refused.set_a = refused.read_a = refused.reference_ut = refused.sensor_ut = Vec3::Constant(std::nan(""));
  std::ofstream(p) << hil_rows_header() << to_csv(applied_row()) << to_csv(refused);
  const HilRows back = read_hil_rows(p.string());
  EXPECT_TRUE(back.bad_row.empty()) << back.bad_row;
  ASSERT_EQ(back.rows.size(), 2u);
  const HilRow want = applied_row();
  const HilRow& got = back.rows[0];
  EXPECT_EQ(got.client, 2);
  EXPECT_EQ(got.id, "step-17");
  EXPECT_EQ(got.result, "applied");
  EXPECT_DOUBLE_EQ(got.applied_t_s, want.applied_t_s);
  EXPECT_EQ(got.field_ut, want.field_ut);
  EXPECT_EQ(got.set_a, want.set_a);
  EXPECT_EQ(got.reference_ut, want.reference_ut);
  EXPECT_EQ(got.sensor_ut, want.sensor_ut);
  EXPECT_DOUBLE_EQ(got.held_until_t_s, want.held_until_t_s);
  EXPECT_DOUBLE_EQ(got.written_t_s, want.written_t_s);
  const HilRow& no = back.rows[1];
  EXPECT_EQ(no.result, "out_of_reach");
  EXPECT_EQ(no.id, "bad_id__x_");  // one field, whatever the client sent
  EXPECT_TRUE(std::isnan(no.applied_t_s));
  EXPECT_FALSE(no.set_a.allFinite());
  EXPECT_EQ(no.field_ut, want.field_ut);
}

TEST(HilRowsFile, AmbientColumnsComeLastAndReadBackAndAFileWithoutThemReadsAsBefore) {
  EXPECT_EQ(hil_rows_header(true), hil_rows_header().substr(0, hil_rows_header().size() - 1) +
                                       ",ambient_x_ut,ambient_y_ut,ambient_z_ut\n");
  helmcal::test_support::TempDir dir("hil-rows-ambient");
  const fs::path with = dir.path() / "with.csv";
  HilRow row = applied_row();
  row.ambient_ut = Vec3(0.125, 0.25, -0.375);
  HilRow before = applied_row();
  before.ambient_ut = Vec3::Constant(std::nan(""));  // before the monitor's first usable sample
  std::ofstream(with) << hil_rows_header(true) << to_csv(before) << to_csv(row);
  const HilRows back = read_hil_rows(with.string());
  EXPECT_TRUE(back.bad_row.empty()) << back.bad_row;
  ASSERT_EQ(back.rows.size(), 2u);
  ASSERT_TRUE(back.rows[0].ambient_ut.has_value());
  EXPECT_FALSE(back.rows[0].ambient_ut->allFinite());
  ASSERT_TRUE(back.rows[1].ambient_ut.has_value());
  EXPECT_EQ(*back.rows[1].ambient_ut, *row.ambient_ut);
  EXPECT_EQ(back.rows[1].held_until_t_s, row.held_until_t_s);

  const fs::path without = dir.path() / "without.csv";
  std::ofstream(without) << hil_rows_header() << to_csv(applied_row());
  const HilRows old = read_hil_rows(without.string());
  EXPECT_TRUE(old.bad_row.empty()) << old.bad_row;
  ASSERT_EQ(old.rows.size(), 1u);
  EXPECT_FALSE(old.rows[0].ambient_ut.has_value());
  EXPECT_EQ(old.rows[0].set_a, applied_row().set_a);
}

TEST(HilFile, RoundTripAndGoldenKeys) {
  HilFile a;
  a.budget_hz = 36.5;
  a.client_timeout_ms = 500;
  a.clients = 3;
  a.updates = 1200;
  a.refused = 4;
  a.latency_p50_ms = 0.75;
  a.latency_p99_ms = 1.5;
  a.latency_max_ms = 3.25;
  a.reply_p99_ms = 1.75;
  a.settled_sets = 2;
  a.settled_max_ms = 31.5;
  a.rate_hz = 24.5;
  a.tracked = 1100;
  a.tracking_rms_ut = Vec3(0.0125, 0.025, 0.03125);
  a.tracking_rms_norm_ut = 0.042;
  a.timeouts = {{2, 40.5, 0.625}};
  a.ended = "stopped by the operator";
  a.time = "2026-12-25T01:00:00Z";
  const nlohmann::json j = a;
  std::vector<std::string> keys;
  for (const auto& [k, v] : j.items()) keys.push_back(k);
  EXPECT_EQ(keys, (std::vector<std::string>{"budget_hz", "client_timeout_ms", "clients", "ended", "latency_max_ms",
                                            "latency_p50_ms", "latency_p99_ms", "rate_hz", "refused", "reply_p99_ms",
                                            "schema_version", "settled_max_ms", "settled_sets", "time", "timeouts", "tracked", "tracking_rms_norm_ut", "tracking_rms_ut",
                                            "updates"}));
  const HilFile b = nlohmann::json::parse(file_text(a)).get<HilFile>();
  EXPECT_DOUBLE_EQ(b.budget_hz, a.budget_hz);
  EXPECT_EQ(b.updates, a.updates);
  EXPECT_DOUBLE_EQ(b.latency_p99_ms, a.latency_p99_ms);
  EXPECT_DOUBLE_EQ(b.reply_p99_ms, a.reply_p99_ms);
  EXPECT_EQ(b.settled_sets, a.settled_sets);
  EXPECT_DOUBLE_EQ(b.settled_max_ms, a.settled_max_ms);
  EXPECT_EQ(b.tracking_rms_ut, a.tracking_rms_ut);
  ASSERT_EQ(b.timeouts.size(), 1u);
  EXPECT_EQ(b.timeouts[0].client, 2);
  EXPECT_DOUBLE_EQ(b.timeouts[0].zero_after_s, 0.625);
  EXPECT_EQ(b.ended, a.ended);
  // No set: the latency is NaN, written null and read back NaN.
  a.latency_p99_ms = std::nan("");
  EXPECT_TRUE(std::isnan(nlohmann::json::parse(file_text(a)).get<HilFile>().latency_p99_ms));
  // A file from before the loop's sets and the settled ones were told apart still reads.
  nlohmann::json older = a;
  older.erase("reply_p99_ms");
  older.erase("settled_sets");
  older.erase("settled_max_ms");
  const HilFile c = older.get<HilFile>();
  EXPECT_TRUE(std::isnan(c.reply_p99_ms));
  EXPECT_EQ(c.settled_sets, 0);
  EXPECT_DOUBLE_EQ(c.updates, a.updates);
}

}  // namespace hil_file_test
