// earth_field.json's monitor part: written with schema_version 2 and its own keys, read back as
// written; a file without one (every file before the monitor existed) still reads, as version 1.
#include <gtest/gtest.h>

#include "golden_keys.hpp"
#include "key_paths.hpp"
#include "sample_files.hpp"

namespace helmcal::runfolder {
namespace earth_field_monitor_test {

using nlohmann::json;

EarthFieldFile with_monitor() {
  EarthFieldFile f = test::sample_earth_field();
  MonitorBaselineRecord m;
  m.position_m = Vec3(0.22, 0.0, -0.18);
  m.earth_field_ut = Vec3(20.1, 1.4, 43.7);
  m.earth_field_sigma_ut = Vec3(0.0007, 0.0008, 0.0006);
  m.coil_matrix_ut_per_a << 36.2, 0.3, 1.9, 0.2, 41.7, 0.0, 2.4, 0.1, 43.1;
  m.coil_matrix_sigma_ut_per_a = Mat3::Constant(0.0004);
  m.samples = 10;
  m.reversals.push_back({"x", 1.5, Vec3(74.4, 1.7, 47.3), Vec3(0.0003, 0.0003, 0.0003), 10});
  f.monitor = m;
  return f;
}

TEST(EarthFieldMonitor, WrittenAsVersionTwoWithItsKeysAndReadBackAsWritten) {
  const EarthFieldFile a = with_monitor();
  const json j = a;
  EXPECT_EQ(j["schema_version"], EarthFieldFile::kSchemaWithMonitor);
  test::Keys expected = test::kEarthFieldKeys;
  for (const char* k : {"monitor", "monitor.coil_matrix_sigma_ut_per_a", "monitor.coil_matrix_ut_per_a",
                        "monitor.earth_field_sigma_ut", "monitor.earth_field_ut", "monitor.position_m",
                        "monitor.reversals", "monitor.reversals[].axis", "monitor.reversals[].current_a",
                        "monitor.reversals[].monitor_ut", "monitor.reversals[].samples", "monitor.reversals[].sem_ut",
                        "monitor.samples", "monitor.is_reference"}) {
    expected.push_back(k);
  }
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(test::key_paths(j), expected);
  const EarthFieldFile b = json::parse(file_text(a)).get<EarthFieldFile>();
  ASSERT_TRUE(b.monitor.has_value());
  EXPECT_EQ(b.schema_version, EarthFieldFile::kSchemaWithMonitor);
  EXPECT_EQ(b.monitor->position_m, a.monitor->position_m);
  EXPECT_EQ(b.monitor->earth_field_ut, a.monitor->earth_field_ut);
  EXPECT_EQ(b.monitor->coil_matrix_ut_per_a, a.monitor->coil_matrix_ut_per_a);
  EXPECT_EQ(b.monitor->coil_matrix_sigma_ut_per_a, a.monitor->coil_matrix_sigma_ut_per_a);
  ASSERT_EQ(b.monitor->reversals.size(), 1u);
  EXPECT_EQ(b.monitor->reversals[0].reference_ut, a.monitor->reversals[0].reference_ut);
  EXPECT_FALSE(b.monitor->is_reference);
}

TEST(EarthFieldMonitor, TheReferenceAsTheMonitorReadsBackAndAnOlderBlockIsASeparateMonitor) {
  EarthFieldFile a = with_monitor();
  a.monitor->is_reference = true;
  const EarthFieldFile b = json::parse(file_text(a)).get<EarthFieldFile>();
  ASSERT_TRUE(b.monitor.has_value());
  EXPECT_TRUE(b.monitor->is_reference);
  // A monitor block written before the key existed: a separate instrument.
  json older = with_monitor();
  older["monitor"].erase("is_reference");
  EXPECT_FALSE(older.get<EarthFieldFile>().monitor->is_reference);
}

TEST(EarthFieldMonitor, AFileWithoutTheMonitorStaysVersionOneAndReads) {
  const json j = test::sample_earth_field();
  EXPECT_EQ(j["schema_version"], 1);
  EXPECT_FALSE(j.contains("monitor"));
  json older = j;
  older.erase("schema_version");
  const EarthFieldFile f = older.get<EarthFieldFile>();
  EXPECT_EQ(f.schema_version, 1);
  EXPECT_FALSE(f.monitor.has_value());
  EXPECT_EQ(f.earth_field_ut, test::sample_earth_field().earth_field_ut);
}

}  // namespace earth_field_monitor_test
}  // namespace helmcal::runfolder
