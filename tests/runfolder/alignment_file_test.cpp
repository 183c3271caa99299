// alignment.json: struct -> text -> struct keeps every field, the keys are the documented ones, and
// a bad file is refused with its path and what to give instead.
#include "runfolder/alignment_file.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>

#include "calibration/rotation.hpp"
#include "common/error.hpp"
#include "key_paths.hpp"
#include "tests/support/temp_dir.hpp"

// A namespace of its own: the test target is one translation unit (unity build).
namespace helmcal::runfolder::alignment_file_test {
namespace {

using calibration::AlignmentSensor;
using nlohmann::json;

std::vector<AlignmentSensor> sample_sensors() {
  Eigen::Matrix3d ca, cb, cc;
  ca << 4e-8, 1e-9, -2e-9, 1e-9, 5e-8, 3e-9, -2e-9, 3e-9, 6e-8;
  cb = 2.0 * ca;
  cc.setConstant(std::numeric_limits<double>::quiet_NaN());  // a fit that could not tell R
  return {{"adcs", calibration::rotation_exp(Vec3(0.0175, 0.0, 0.0)), ca,
           {Vec3(10, 0, 0), Vec3(0, 20, 0), Vec3(0, 0, 30)}},
          {"payload", calibration::rotation_exp(Vec3(0.0, -0.0436, 0.0)), cb,
           {Vec3(10.1, 0, 0), Vec3(0, 20, 0.2), Vec3(0, 0.3, 30)}},
          {"boom", Eigen::Matrix3d::Identity(), cc, {}}};
}

AlignmentFile sample_file() {
  const auto sensors = sample_sensors();
  AlignmentFile f = alignment_file(sensors, calibration::relative_alignments(sensors));
  f.pairs[0].residual_ut.push_back(std::numeric_limits<double>::quiet_NaN());  // null in the file
  return f;
}

bool same(const Mat3& a, const Mat3& b) {
  for (int i = 0; i < 9; ++i)
    if (!(a.data()[i] == b.data()[i] || (std::isnan(a.data()[i]) && std::isnan(b.data()[i])))) return false;
  return true;
}
bool same(const Vec3& a, const Vec3& b) {
  for (int i = 0; i < 3; ++i)
    if (!(a(i) == b(i) || (std::isnan(a(i)) && std::isnan(b(i))))) return false;
  return true;
}

void expect_same(const AlignmentFile& a, const AlignmentFile& b) {
  EXPECT_EQ(b.schema_version, kSchemaVersion);
  ASSERT_EQ(b.sensors.size(), a.sensors.size());
  for (std::size_t i = 0; i < a.sensors.size(); ++i) {
    EXPECT_EQ(b.sensors[i].name, a.sensors[i].name);
    EXPECT_TRUE(same(b.sensors[i].rotation, a.sensors[i].rotation)) << i;
    EXPECT_TRUE(same(b.sensors[i].rotation_sigma_deg, a.sensors[i].rotation_sigma_deg)) << i;
    EXPECT_TRUE(same(b.sensors[i].rotation_covariance_rad2, a.sensors[i].rotation_covariance_rad2)) << i;
  }
  ASSERT_EQ(b.pairs.size(), a.pairs.size());
  for (std::size_t i = 0; i < a.pairs.size(); ++i) {
    const AlignmentPairRecord &x = a.pairs[i], &y = b.pairs[i];
    EXPECT_EQ(y.sensor_a, x.sensor_a);
    EXPECT_EQ(y.sensor_b, x.sensor_b);
    EXPECT_TRUE(same(y.rotation, x.rotation)) << i;
    EXPECT_TRUE(same(y.axis, x.axis)) << i;
    EXPECT_EQ(y.angle_deg, x.angle_deg);
    EXPECT_TRUE(same(y.sigma_deg, x.sigma_deg)) << i;
    EXPECT_EQ(y.residual_rms_ut, x.residual_rms_ut);
    EXPECT_EQ(y.residual_max_ut, x.residual_max_ut);
    ASSERT_EQ(y.residual_ut.size(), x.residual_ut.size());
    for (std::size_t k = 0; k < x.residual_ut.size(); ++k)
      EXPECT_TRUE(y.residual_ut[k] == x.residual_ut[k] ||
                  (std::isnan(y.residual_ut[k]) && std::isnan(x.residual_ut[k])));
  }
}

TEST(AlignmentFile, RoundTripKeepsEveryField) {
  const AlignmentFile a = sample_file();
  ASSERT_EQ(a.pairs.size(), 3u);
  EXPECT_EQ(a.pairs[0].residual_ut.size(), 4u);  // three points and the NaN
  EXPECT_TRUE(a.pairs[1].residual_ut.empty());   // boom has no vectors
  EXPECT_TRUE(std::isnan(a.sensors[2].rotation_sigma_deg.x()));
  expect_same(a, json::parse(file_text(a)).get<AlignmentFile>());
}

TEST(AlignmentFile, WrittenAndReadBackFromTheRunFolder) {
  test_support::TempDir dir("alignment-file");
  const std::string path = (dir.path() / AlignmentFile::kFileName).string();
  const AlignmentFile a = sample_file();
  write_alignment_file(path, a);
  const AlignmentFile b = read_alignment_file(path);
  expect_same(a, b);
  // The pairs come back as the calibration computed them, covariance included.
  const auto sensors = sample_sensors();
  const auto original = calibration::relative_alignments(sensors);
  const auto again = relative_alignments(b);
  ASSERT_EQ(again.size(), original.size());
  EXPECT_TRUE(same(again[0].covariance_rad2, original[0].covariance_rad2));
  EXPECT_TRUE(same(again[0].rotation, original[0].rotation));
  EXPECT_EQ(again[0].residual.rms_ut, original[0].residual.rms_ut);
}

TEST(AlignmentFile, KeysAreTheDocumentedOnes) {
  const std::vector<std::string> keys = {
      "pairs", "pairs[].angle_deg", "pairs[].axis", "pairs[].residual_max_ut", "pairs[].residual_rms_ut",
      "pairs[].residual_ut", "pairs[].rotation", "pairs[].sensor_a", "pairs[].sensor_b", "pairs[].sigma_deg",
      "schema_version", "sensors", "sensors[].name", "sensors[].rotation", "sensors[].rotation_covariance_rad2",
      "sensors[].rotation_sigma_deg"};
  EXPECT_EQ(test::key_paths(json(sample_file())), keys);
}

std::string read_error(const std::string& path) {
  try {
    read_alignment_file(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(AlignmentFile, ABadFileSaysWhichAndWhatToDo) {
  test_support::TempDir dir("alignment-bad");
  const std::string path = (dir.path() / "alignment.json").string();
  EXPECT_NE(read_error(path).find("cannot read it"), std::string::npos) << read_error(path);
  auto write = [&](const std::string& text) { std::ofstream(path, std::ios::binary) << text; };
  write("{not json");
  EXPECT_NE(read_error(path).find(path + ": not a readable alignment.json"), std::string::npos) << read_error(path);
  json j = sample_file();
  j["pairs"][0].erase("sigma_deg");
  write(j.dump());
  EXPECT_NE(read_error(path).find("sigma_deg"), std::string::npos) << read_error(path);
  j = sample_file();
  j["pairs"][1]["sensor_b"] = "magnetorquer";
  write(j.dump());
  EXPECT_NE(read_error(path).find("'magnetorquer', which is not under \"sensors\""), std::string::npos)
      << read_error(path);
  j = sample_file();
  j["schema_version"] = kSchemaVersion + 1;
  write(j.dump());
  EXPECT_EQ(read_error(path).rfind(path + ": ", 0), 0u) << read_error(path);
  EXPECT_NE(read_error(path), "no error");
}

}  // namespace
}  // namespace helmcal::runfolder::alignment_file_test
