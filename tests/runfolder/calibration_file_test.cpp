#include <gtest/gtest.h>

#include "tests/support/temp_dir.hpp"
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "common/error.hpp"
#include "runfolder/schema.hpp"
#include "runfolder/calibration_file.hpp"

namespace helmcal::runfolder {
namespace {

namespace fs = std::filesystem;
using namespace calibration;

CalibrationReport sample_report() {
  CalibrationReport r;
  r.field_ut = 60.0;
  r.samples_used = 800;
  r.points = 200;
  r.rejected_non_finite = 2;
  r.rejected_overflow = 1;
  r.fit.solver = "lm";
  r.fit.iterations = 6;
  r.fit.converged = true;
  r.fit.stop_reason = "done";
  r.fit.constants = Constants::paper_table1();
  r.fit.sigma.C = Vec3(1e-4, 2e-4, 3e-4);
  r.fit.sigma.O_zx = std::nan("");  // non-finite survives as null -> NaN
  for (int i = 0; i < kParameterCount; ++i)
    for (int j = 0; j < kParameterCount; ++j) r.fit.correlation(i, j) = i == j ? 1.0 : 0.01 * (i - j);
  r.fit.covariance = 1e-6 * r.fit.correlation;
  r.fit.history = {{0, -0.47, 0.43, 0.25, 0.03}, {1, -0.001, 0.001, 0.0005, 1e-7}};
  r.before = {-0.4753, 0.4284, 54.2, 15.3, -0.5};
  r.after = {-0.003, 0.004, 0.47, 0.076, 0.0};
  r.noise_floor_ut = 0.0785;
  r.residual_to_floor = 0.97;
  r.noise_sigma_ut = 0.149;
  r.noise_source = "repeats";
  r.heading_before = HeadingStats{56.2, 20.1};
  r.heading_after = HeadingStats{0.26, 0.08};
  r.verdict = {false, {"reason one", "reason two"}};
  return r;
}

class CalibrationJson : public ::testing::Test {
 protected:
  test_support::TempDir scratch_{"calibration-json"};
  const fs::path dir_ = scratch_.path();
};

TEST_F(CalibrationJson, HasTheIssueKeysInTheirShapes) {
  const nlohmann::json j = nlohmann::json::parse(runfolder::calibration_json_text(sample_report()));
  EXPECT_EQ(j["field_ut"], 60.0);
  EXPECT_EQ(j["solver"]["name"], "lm");
  EXPECT_EQ(j["solver"]["iterations"], 6);
  EXPECT_EQ(j["solver"]["converged"], true);
  EXPECT_EQ(j["constants"]["A"][0], -0.4535);
  EXPECT_EQ(j["constants"]["O"]["yx"], 0.0992);
  EXPECT_TRUE(j["sigma"]["O"]["zx"].is_null());
  EXPECT_EQ(j["metrics"]["before"]["pp_ut"], 54.2);
  EXPECT_EQ(j["metrics"]["after"]["std_ut"], 0.076);
  EXPECT_EQ(j["accepted"], false);
  EXPECT_EQ(j["reasons"].size(), 2u);
  EXPECT_EQ(j["parameter_order"][9], "Oyx");
  EXPECT_EQ(j["correlation"].size(), 12u);
  EXPECT_EQ(j["history"][1]["iteration"], 1);
  EXPECT_EQ(j["rejected"]["overflow"], 1);
  EXPECT_EQ(j["noise_source"], "repeats");
  EXPECT_EQ(j["heading"]["before"]["max_deg"], 56.2);
  EXPECT_FALSE(j["heading"].contains("offsets_only"));
}

TEST_F(CalibrationJson, WriteThenReadRoundTrips) {
  const std::string p = (dir_ / "calibration.json").string();
  const CalibrationReport a = sample_report();
  runfolder::write_calibration_json(p, a);
  const CalibrationReport b = runfolder::read_calibration_json(p);
  EXPECT_EQ(b.fit.constants.to_vector(), a.fit.constants.to_vector());
  EXPECT_TRUE(std::isnan(b.fit.sigma.O_zx));
  EXPECT_EQ(b.fit.sigma.C, a.fit.sigma.C);
  EXPECT_EQ(b.fit.correlation, a.fit.correlation);
  EXPECT_EQ(b.fit.covariance, a.fit.covariance);
  EXPECT_EQ(b.fit.history.size(), 2u);
  EXPECT_EQ(b.fit.history[0].delta_min, -0.47);
  EXPECT_EQ(b.before.pp_ut, a.before.pp_ut);
  EXPECT_EQ(b.after.std_ut, a.after.std_ut);
  EXPECT_EQ(b.verdict.reasons, a.verdict.reasons);
  EXPECT_FALSE(b.verdict.accepted);
  EXPECT_EQ(b.points, 200);
  EXPECT_EQ(b.rejected_non_finite, 2);
  EXPECT_EQ(b.noise_source, "repeats");
  ASSERT_TRUE(b.heading_after);
  EXPECT_EQ(b.heading_after->rms_deg, 0.08);
  EXPECT_FALSE(b.heading_offsets_only);
  int files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir_)) ++files;
  EXPECT_EQ(files, 1);  // the temp file was renamed, not left behind
}

// Where the field magnitude and the solver's start came from.
TEST_F(CalibrationJson, TheSourcesOfTheFieldAndTheStartRoundTrip) {
  CalibrationReport a = sample_report();
  a.fit.start_method = "sphere";
  a.fit.start_centre = Vec3(0.5, -0.25, 1.0);
  a.field_source = "igrf";
  a.field_place = FieldPlace{48.15, 17.11, 0.14, "2025-06-01", 2025.413};
  const nlohmann::json j = nlohmann::json::parse(runfolder::calibration_json_text(a));
  EXPECT_EQ(j["start_method"], "sphere");
  EXPECT_EQ(j["start_centre_ut"][2], 60.0);  // normalised 1.0 at 60 uT
  EXPECT_EQ(j["field_source"], "igrf");
  EXPECT_EQ(j["field_igrf"]["latitude_deg"], 48.15);
  EXPECT_EQ(j["field_igrf"]["date"], "2025-06-01");
  const std::string p = (dir_ / "calibration.json").string();
  runfolder::write_calibration_json(p, a);
  const CalibrationReport b = runfolder::read_calibration_json(p);
  EXPECT_EQ(b.fit.start_method, "sphere");
  EXPECT_NEAR((b.fit.start_centre - a.fit.start_centre).norm(), 0.0, 1e-15);
  EXPECT_EQ(b.field_source, "igrf");
  ASSERT_TRUE(b.field_place);
  EXPECT_EQ(b.field_place->longitude_deg, 17.11);
  EXPECT_EQ(b.field_place->altitude_km, 0.14);
  EXPECT_EQ(b.field_place->date, "2025-06-01");
  EXPECT_EQ(b.field_place->decimal_year, 2025.413);

  // The campaign's calibrate step sets nothing: its field is the procedure's.
  EXPECT_EQ(nlohmann::json::parse(runfolder::calibration_json_text(CalibrationReport{}))["field_source"], "campaign");
  EXPECT_FALSE(nlohmann::json::parse(runfolder::calibration_json_text(sample_report())).contains("field_igrf"));
}

// A file written before the closed-form start has neither key: it still reads, with the sources unknown
// (empty), not guessed as the campaign's.
TEST_F(CalibrationJson, AnOlderFileWithoutTheSourcesStillReads) {
  nlohmann::json j = nlohmann::json::parse(runfolder::calibration_json_text(sample_report()));
  j.erase("field_source");
  j.erase("start_method");
  j.erase("start_centre_ut");
  const std::string p = (dir_ / "old.json").string();
  std::ofstream(p) << j.dump(2);
  const CalibrationReport b = runfolder::read_calibration_json(p);
  EXPECT_EQ(b.field_source, "");
  EXPECT_EQ(b.fit.start_method, "");
  EXPECT_FALSE(b.field_place);
  EXPECT_EQ(b.fit.constants.to_vector(), Constants::paper_table1().to_vector());
}

TEST_F(CalibrationJson, BadFilesAreInputErrorsNamingTheKey) {
  const std::string p = (dir_ / "bad.json").string();
  std::ofstream(p) << "{ not json";
  EXPECT_THROW(runfolder::read_calibration_json(p), InputError);
  nlohmann::json j = nlohmann::json::parse(runfolder::calibration_json_text(sample_report()));
  j["constants"].erase("B");
  std::ofstream(p, std::ios::trunc) << j.dump();
  try {
    runfolder::read_calibration_json(p);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(p + ": key 'constants.B' is missing"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(runfolder::read_calibration_json((dir_ / "none.json").string()), InputError);
}

// The shortest text nlohmann writes for a double reads back as the same bits, also for doubles
// whose decimal form is long or near the ends of the range.
TEST_F(CalibrationJson, AwkwardDoublesReadBackBitForBit) {
  const double awkward[] = {0.1 + 0.2, 1e-300, 123456.789012345678, -2.2250738585072014e-308,
                            4.9406564584124654e-324, 1.7976931348623157e308, 1.0 / 3.0, -0.0};
  CalibrationReport a = sample_report();
  a.field_ut = awkward[2];
  a.fit.constants.C = Vec3(awkward[0], awkward[1], awkward[2]);
  a.fit.constants.B = Vec3(awkward[3], awkward[4], awkward[5]);
  a.fit.constants.O_yx = awkward[6];
  a.noise_floor_ut = awkward[7];
  for (int i = 0; i < kParameterCount; ++i)
    for (int j = 0; j < kParameterCount; ++j) a.fit.covariance(i, j) = awkward[(i + j) % 8] / (i + 1);
  const std::string p = (dir_ / CalibrationFile::kFileName).string();
  runfolder::write_calibration_json(p, a);
  const CalibrationReport b = runfolder::read_calibration_json(p);
  const auto same_bits = [](double x, double y) { return std::memcmp(&x, &y, sizeof x) == 0; };
  EXPECT_TRUE(same_bits(b.field_ut, a.field_ut));
  for (int k = 0; k < 3; ++k) {
    EXPECT_TRUE(same_bits(b.fit.constants.C(k), a.fit.constants.C(k))) << k;
    EXPECT_TRUE(same_bits(b.fit.constants.B(k), a.fit.constants.B(k))) << k;
  }
  EXPECT_TRUE(same_bits(b.fit.constants.O_yx, a.fit.constants.O_yx));
  EXPECT_TRUE(same_bits(b.noise_floor_ut, a.noise_floor_ut));
  for (int i = 0; i < kParameterCount; ++i)
    for (int j = 0; j < kParameterCount; ++j)
      EXPECT_TRUE(same_bits(b.fit.covariance(i, j), a.fit.covariance(i, j))) << i << "," << j;
  // And writing what was read gives the same text: nothing drifts on a second round.
  const auto first = nlohmann::json::parse(runfolder::calibration_json_text(a));
  const auto second = nlohmann::json::parse(runfolder::calibration_json_text(b));
  for (const char* key : {"field_ut", "constants", "covariance", "noise_floor_ut"})
    EXPECT_EQ(second[key].dump(), first[key].dump()) << key;
}

// The top-level keys of a file with every block are exactly the key list, and a file with none of
// the optional blocks writes a subset of it.
TEST_F(CalibrationJson, WritesTheKeysOfItsKeyListAndNoOther) {
  CalibrationReport full = sample_report();
  full.field_source = "igrf";
  full.field_place = FieldPlace{48.15, 17.11, 0.14, "2025-06-01", 2025.413};
  full.cross_validation = CrossValidation{};
  full.vector = VectorReport{};
  full.ellipsoid = EllipsoidReport{};
  std::vector<std::string> written, listed(CalibrationFile::kKeys.begin(), CalibrationFile::kKeys.end());
  const nlohmann::json full_file = nlohmann::json::parse(runfolder::calibration_json_text(full));
  for (const auto& [key, value] : full_file.items()) written.push_back(key);
  std::sort(written.begin(), written.end());
  std::sort(listed.begin(), listed.end());
  EXPECT_EQ(written, listed);
  const nlohmann::json bare_file = nlohmann::json::parse(runfolder::calibration_json_text({}));
  for (const auto& [key, value] : bare_file.items()) EXPECT_TRUE(std::binary_search(listed.begin(), listed.end(), key)) << key;
}

// A file written before schema_version existed reads as version 1; a newer one is refused.
TEST_F(CalibrationJson, AFileWithoutSchemaVersionReadsAndANewerOneIsRefused) {
  nlohmann::json j = nlohmann::json::parse(runfolder::calibration_json_text(sample_report()));
  j.erase("schema_version");
  const std::string p = (dir_ / "old.json").string();
  std::ofstream(p) << j.dump(2);
  EXPECT_EQ(runfolder::read_calibration_json(p).fit.constants.to_vector(), Constants::paper_table1().to_vector());
  j["schema_version"] = kSchemaVersion + 1;
  std::ofstream(p, std::ios::trunc) << j.dump(2);
  EXPECT_THROW(runfolder::read_calibration_json(p), InputError);
}

}  // namespace
}  // namespace helmcal::runfolder
