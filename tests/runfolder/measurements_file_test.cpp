// measurements.csv through its one owner: every number reads back as the double that was written,
// the strict reader and the live reader agree on a whole file, and the live reader leaves out a
// torn last row instead of failing.
#include <cmath>
#include <fstream>
#include <limits>

#include <gtest/gtest.h>

#include "runfolder/measurements_file.hpp"
#include "tests/support/temp_dir.hpp"

namespace helmcal::runfolder {
namespace {

// Values that a fixed number of significant digits would not keep: a resumed run must compute
// with exactly what an unbroken run had in memory.
MeasurementRow awkward_row(long point, int sample) {
  MeasurementRow r;
  r.orientation = "z180";
  r.point = point;
  r.sample = sample;
  r.target_coil_ut = Eigen::Vector3d(0.1 + 0.2, -1.0 / 3.0, 48.123456789012345);
  r.target_sensor_ut = Eigen::Vector3d(std::nextafter(1.0, 2.0), -0.0, 1e-300);
  r.set_a = Eigen::Vector3d(2.0 / 3.0, -2.5e-305, 1.0000001);
  r.readback_a = Eigen::Vector3d(0.333333333333333, 1e17, -7.25);
  r.raw = {-2048, 0, 2047};
  r.field_ut = Eigen::Vector3d(std::sqrt(2.0), -std::acos(-1.0), 65.4321);
  r.overflow = sample == 1;
  r.invalid = sample == 2;
  r.time = "2026-12-21T22:00:00.125Z";
  r.sensor = point % 2 == 0 ? "adcs" : "boom_2";
  if (point % 2 == 1) {  // a run with a monitor; the even points are one without
    r.ambient_ut = Eigen::Vector3d(1.0 / 7.0, -0.0, 4.5e-310);
    r.ambient_spread_ut = 0.125;
  }
  return r;
}

// Where column `index` (0-based) of a row starts.
std::size_t column_start(const std::string& line, std::size_t index) {
  std::size_t at = 0;
  for (std::size_t i = 0; i < index; ++i) at = line.find(',', at) + 1;
  return at;
}

constexpr std::size_t kTimeColumn = 23;
constexpr std::size_t kSensorColumn = 24;
constexpr std::size_t kAmbientColumn = 25;

void expect_same(const MeasurementRow& a, const MeasurementRow& b) {
  EXPECT_EQ(a.orientation, b.orientation);
  EXPECT_EQ(a.point, b.point);
  EXPECT_EQ(a.sample, b.sample);
  // Bit for bit, not within a tolerance.
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(a.target_coil_ut(k), b.target_coil_ut(k)) << k;
    EXPECT_EQ(a.target_sensor_ut(k), b.target_sensor_ut(k)) << k;
    EXPECT_EQ(a.set_a(k), b.set_a(k)) << k;
    EXPECT_EQ(a.readback_a(k), b.readback_a(k)) << k;
    EXPECT_EQ(a.field_ut(k), b.field_ut(k)) << k;
    EXPECT_EQ(a.raw[static_cast<std::size_t>(k)], b.raw[static_cast<std::size_t>(k)]) << k;
  }
  EXPECT_EQ(std::signbit(a.target_sensor_ut(1)), std::signbit(b.target_sensor_ut(1))) << "-0 stays -0";
  EXPECT_EQ(a.overflow, b.overflow);
  EXPECT_EQ(a.invalid, b.invalid);
  EXPECT_EQ(a.time, b.time);
  EXPECT_EQ(a.sensor, b.sensor);
  ASSERT_EQ(a.ambient_ut.has_value(), b.ambient_ut.has_value());
  ASSERT_EQ(a.ambient_spread_ut.has_value(), b.ambient_spread_ut.has_value());
  if (a.ambient_ut) {
    for (int k = 0; k < 3; ++k) EXPECT_EQ((*a.ambient_ut)(k), (*b.ambient_ut)(k)) << k;
    EXPECT_EQ(std::signbit((*a.ambient_ut)(1)), std::signbit((*b.ambient_ut)(1)));
    EXPECT_EQ(*a.ambient_spread_ut, *b.ambient_spread_ut);
  }
}

std::string write_file(const test_support::TempDir& dir, const std::vector<MeasurementRow>& rows,
                       const std::string& tail = "") {
  const std::string path = (dir.path() / MeasurementsFile::kFileName).string();
  {
    MeasurementsFile file(path, measurements_header({{"procedure", "test"}}));
    file.append_point(to_csv(rows) + tail);
    file.sync();
  }
  return path;
}

TEST(MeasurementsFile, EveryNumberReadsBackAsTheSameDouble) {
  const test_support::TempDir dir("measurements");
  const std::vector<MeasurementRow> rows{awkward_row(0, 0), awkward_row(0, 1), awkward_row(7, 2)};
  ASSERT_TRUE(rows[2].ambient_ut.has_value());
  ASSERT_FALSE(rows[0].ambient_ut.has_value());
  const auto back = read_measurements(write_file(dir, rows));
  ASSERT_EQ(back.size(), rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) expect_same(rows[i], back[i]);
}

TEST(MeasurementsFile, AJournalRecordsRowsParseBackOneByOne) {
  for (const MeasurementRow& row : {awkward_row(3, 2), awkward_row(4, 2)}) {
    std::string line = to_csv(row);
    ASSERT_EQ(line.back(), '\n');
    line.pop_back();
    const auto back = parse_measurement_row(line);
    ASSERT_TRUE(back.has_value());
    expect_same(row, *back);
    EXPECT_FALSE(back->usable()) << "invalid";
  }
}

TEST(MeasurementsFile, ATornRowIsNoRow) {
  std::string line = to_csv(awkward_row(1, 0));
  line.pop_back();
  // Cut anywhere before the time column's first character: too few columns, or a number cut short.
  const std::size_t time_starts = column_start(line, kTimeColumn);
  for (std::size_t cut = 0; cut < time_starts; ++cut) {
    EXPECT_FALSE(parse_measurement_row(std::string_view(line).substr(0, cut)).has_value()) << "cut at " << cut;
  }
  // Cut within the ambient columns: too few of them.
  for (std::size_t cut = column_start(line, kAmbientColumn); cut < column_start(line, kAmbientColumn + 3); ++cut) {
    EXPECT_FALSE(parse_measurement_row(std::string_view(line).substr(0, cut)).has_value()) << "cut at " << cut;
  }
  // Cut just before the sensor column: a row of the older form, which had none, and reads as the
  // one sensor of such a run.
  const auto older = parse_measurement_row(std::string_view(line).substr(0, column_start(line, kSensorColumn) - 1));
  ASSERT_TRUE(older.has_value());
  EXPECT_EQ(older->sensor, "sensor");
  // Cut just before the ambient columns: the form before them, with its sensor and no ambient.
  const auto before_ambient = parse_measurement_row(std::string_view(line).substr(0, column_start(line, kAmbientColumn) - 1));
  ASSERT_TRUE(before_ambient.has_value());
  EXPECT_EQ(before_ambient->sensor, "boom_2");
  EXPECT_FALSE(before_ambient->ambient_ut.has_value());
  // Ambient columns half filled are no row.
  std::string half = line.substr(0, column_start(line, kAmbientColumn)) + "0.1,,,";
  EXPECT_FALSE(parse_measurement_row(half).has_value());
  EXPECT_FALSE(parse_measurement_row(line + ",extra").has_value()) << "a column too many";
  EXPECT_FALSE(parse_measurement_row("z180,1,0,a,b,c,1,2,3,4,5,6,7,8,9,1,2,3,4,5,6,0,0,t").has_value());
}

TEST(MeasurementsFile, TheLiveReaderLeavesOutATornLastRowAndAgreesOtherwise) {
  const test_support::TempDir dir("measurements-live");
  const std::vector<MeasurementRow> rows{awkward_row(0, 0), awkward_row(1, 0)};
  std::string torn = to_csv(awkward_row(2, 0));
  torn.resize(torn.size() / 2);
  const std::string path = write_file(dir, rows, torn);
  const auto so_far = read_measurements_so_far(path);
  ASSERT_EQ(so_far.size(), 2u);
  for (std::size_t i = 0; i < rows.size(); ++i) expect_same(rows[i], so_far[i]);
  EXPECT_THROW(read_measurements(path), std::exception) << "the strict reader names the torn row";
}

TEST(MeasurementsFile, TheLiveReaderLeavesOutALastRowWithoutItsNewlineEvenWhenItParses) {
  const test_support::TempDir dir("measurements-live-name");
  const std::vector<MeasurementRow> rows{awkward_row(0, 0)};
  std::string torn = to_csv(awkward_row(1, 0));
  torn.resize(torn.size() - 3);  // the spread "0.125\n" cut to "0.1": a valid number, not this row's
  ASSERT_TRUE(parse_measurement_row(torn).has_value());
  const auto so_far = read_measurements_so_far(write_file(dir, rows, torn));
  ASSERT_EQ(so_far.size(), 1u);
  expect_same(rows[0], so_far[0]);
}

TEST(MeasurementsFile, AFileFromBeforeTheSensorColumnReadsAsItsOneSensor) {
  const test_support::TempDir dir("measurements-older");
  const std::string path = (dir.path() / MeasurementsFile::kFileName).string();
  MeasurementRow row = awkward_row(3, 0);
  std::string header = measurements_header({});
  header.erase(header.rfind(",sensor"), std::string::npos);
  std::string line = to_csv(row);
  line.erase(column_start(line, kSensorColumn) - 1);
  std::ofstream(path) << header << "\n" << line << "\n";
  row.sensor = "sensor";
  row.ambient_ut.reset();
  row.ambient_spread_ut.reset();
  for (const auto& back : {read_measurements(path), read_measurements_so_far(path)}) {
    ASSERT_EQ(back.size(), 1u);
    expect_same(row, back[0]);
  }
}

TEST(MeasurementsFile, AFileFromBeforeTheAmbientColumnsReadsWithoutThem) {
  const test_support::TempDir dir("measurements-before-ambient");
  const std::string path = (dir.path() / MeasurementsFile::kFileName).string();
  MeasurementRow row = awkward_row(3, 0);
  ASSERT_TRUE(row.ambient_ut.has_value());
  std::string header = measurements_header({});
  header.erase(header.rfind(",ambient_x_ut"), std::string::npos);
  std::string line = to_csv(row);
  line.erase(column_start(line, kAmbientColumn) - 1);
  std::ofstream(path) << header << "\n" << line << "\n";
  row.ambient_ut.reset();
  row.ambient_spread_ut.reset();
  for (const auto& back : {read_measurements(path), read_measurements_so_far(path)}) {
    ASSERT_EQ(back.size(), 1u);
    expect_same(row, back[0]);
  }
}

TEST(MeasurementsFile, TheLiveReaderGivesNoRowsForAFileWithOtherColumns) {
  const test_support::TempDir dir("measurements-foreign");
  const std::string path = (dir.path() / "other.csv").string();
  std::ofstream(path) << "# not ours\norientation,point,sample\nz180,1,0\n";
  EXPECT_TRUE(read_measurements_so_far(path).empty());
}

}  // namespace
}  // namespace helmcal::runfolder
