#include "common/error.hpp"
#include "runfolder/journal_records.hpp"
#include "runfolder/schema.hpp"

#include <gtest/gtest.h>

namespace helmcal::runfolder {
namespace {

using nlohmann::json;

// Every record survives to_json -> from_json, and its keys are the ones journals have always had
// (resume and the users' tools read them).
template <class Record>
Record round_trip(const Record& r, const std::vector<std::string>& expected_keys) {
  const json j = to_json(JournalRecord(r));
  std::vector<std::string> keys;
  for (const auto& [k, v] : j.items()) keys.push_back(k);
  std::sort(keys.begin(), keys.end());
  std::vector<std::string> expected = expected_keys;
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(keys, expected) << j.dump();
  const JournalRecord back = journal_record_from_json(json::parse(j.dump()));
  EXPECT_TRUE(std::holds_alternative<Record>(back)) << j.dump();
  return std::get<Record>(back);
}

TEST(JournalRecords, StartStateEndRoundTrip) {
  const auto s = round_trip(StartRecord{"abc", "def", true, "2026-01-01T00:00:00.000Z", 812},
                            {"event", "schema_version", "procedure_hash", "config_hash", "resume", "time", "csv_bytes"});
  EXPECT_EQ(s.procedure_hash, "abc");
  EXPECT_EQ(s.config_hash, "def");
  EXPECT_TRUE(s.resume);
  EXPECT_EQ(s.csv_bytes, 812u);
  const auto st = round_trip(StateRecord{"running", "pausing", "Ctrl-C", "t"}, {"event", "from", "to", "reason", "time"});
  EXPECT_EQ(st.from, "running");
  EXPECT_EQ(st.to, "pausing");
  EXPECT_EQ(st.reason, "Ctrl-C");
  const auto e = round_trip(EndRecord{"aborted", "by the operator", "t2"}, {"event", "outcome", "reason", "time"});
  EXPECT_EQ(e.outcome, "aborted");
  EXPECT_EQ(e.reason, "by the operator");
  EXPECT_EQ(e.time, "t2");
  const auto g = round_trip(GuardianRecord{"made safe", "readback 0.000 A", "t3"}, {"event", "action", "detail", "time"});
  EXPECT_EQ(g.action, "made safe");
  EXPECT_EQ(g.detail, "readback 0.000 A");
  EXPECT_EQ(g.time, "t3");
}

TEST(JournalRecords, AJournalOfANewerHelmcalIsRefused) {
  json start = to_json(JournalRecord{StartRecord{"abc", "def", false, "t", 0}});
  start["schema_version"] = kSchemaVersion + 1;
  EXPECT_THROW(journal_record_from_json(start), InputError);
  start.erase("schema_version");  // written before the key existed: version 1
  EXPECT_TRUE(std::holds_alternative<StartRecord>(journal_record_from_json(start)));
}

TEST(JournalRecords, PointCarriesItsRowsExactly) {
  const std::string rows = "initial,3,0,1,2,3\ninitial,3,1,1,2,3\n";
  const auto p = round_trip(PointRecord{4, "z180", 3, 123456, rows},
                            {"event", "step", "orientation", "point", "csv_bytes", "csv_rows"});
  EXPECT_EQ(p.step, 4);
  EXPECT_EQ(p.orientation, "z180");
  EXPECT_EQ(p.point, 3);
  EXPECT_EQ(p.csv_bytes, 123456u);
  EXPECT_EQ(p.csv_rows, rows);
  // A journal written before points carried their rows still reads.
  const auto old = std::get<PointRecord>(journal_record_from_json(
      json::parse(R"({"event":"point","step":2,"orientation":"initial","point":7,"csv_bytes":99})")));
  EXPECT_EQ(old.point, 7);
  EXPECT_FALSE(old.csv_rows);
}

TEST(JournalRecords, StepDoneKeepsTheEarthFieldForResume) {
  StepDoneRecord r{1, "earth_field", "t", Vec3(20.0, 1.5, 43.5), Mat3::Identity() * 40.0, {}, {}};
  (*r.matrix_used_ut_per_a)(0, 2) = 0.25;
  const auto back = round_trip(r, {"event", "step", "kind", "time", "earth_field_ut", "matrix_used_ut_per_a"});
  EXPECT_EQ(back.kind, "earth_field");
  ASSERT_TRUE(back.earth_field_ut && back.matrix_used_ut_per_a);
  EXPECT_EQ(*back.earth_field_ut, *r.earth_field_ut);
  EXPECT_EQ(*back.matrix_used_ut_per_a, *r.matrix_used_ut_per_a);
  const auto plain = round_trip(StepDoneRecord{3, "sweep", "t", {}, {}, {}, {}}, {"event", "step", "kind", "time"});
  EXPECT_FALSE(plain.earth_field_ut);
}

TEST(JournalRecords, UnknownOrIncompleteRecordsAreRefused) {
  EXPECT_THROW(journal_record_from_json(json::parse(R"({"event":"bogus"})")), std::invalid_argument);
  EXPECT_THROW(journal_record_from_json(json::parse(R"({"event":"point","step":1})")), json::exception);
  EXPECT_THROW(journal_record_from_json(json::parse(R"({"step":1})")), json::exception);
}

}  // namespace
}  // namespace helmcal::runfolder
