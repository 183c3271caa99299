// struct -> JSON -> struct gives the struct back, for every file and every optional key; a
// reader that drops or misplaces a key the writer writes fails here.
#include <gtest/gtest.h>

#include <cmath>

#include "common/error.hpp"
#include "sample_files.hpp"

namespace helmcal::runfolder {
namespace {

using nlohmann::json;

// Through the file's text, exactly as the sequencer writes it and the report reads it.
template <typename File>
File through_text(const File& f) {
  return json::parse(file_text(f)).template get<File>();
}

TEST(RoundTrip, CageKeepsEveryField) {
  const CageFile a = test::sample_cage();
  const CageFile b = through_text(a);
  EXPECT_EQ(b.schema_version, kSchemaVersion);
  EXPECT_EQ(b.earth_field_ut, a.earth_field_ut);
  EXPECT_EQ(b.earth_field_sigma_ut, a.earth_field_sigma_ut);
  EXPECT_EQ(b.coil_matrix_ut_per_a, a.coil_matrix_ut_per_a);
  EXPECT_EQ(b.coil_matrix_sigma_ut_per_a, a.coil_matrix_sigma_ut_per_a);
  EXPECT_EQ(b.matrix_used_ut_per_a, a.matrix_used_ut_per_a);
  EXPECT_EQ(b.matrix_used, "configured");
  EXPECT_EQ(b.time, a.time);
  EXPECT_EQ(b.lab_config, "lab.yaml");
  EXPECT_EQ(b.lab_config_hash, "0123abcd");
}

TEST(RoundTrip, PlaybackKeepsEveryField) {
  const PlaybackFile a = test::sample_playback();
  const PlaybackFile b = through_text(a);
  EXPECT_EQ(b.schema_version, kSchemaVersion);
  EXPECT_EQ(b.profile, a.profile);
  EXPECT_EQ(b.speed, 2.0);
  EXPECT_EQ(b.loop, 3);
  EXPECT_EQ(b.updates, 1803);
  EXPECT_EQ(b.updates_this_invocation, 900);
  EXPECT_EQ(b.fixture_to_coil, a.fixture_to_coil);
  EXPECT_EQ(b.ambient_start_ut, a.ambient_start_ut);
  EXPECT_EQ(b.ambient_end_ut, a.ambient_end_ut);
  EXPECT_EQ(b.ambient_drift_ut, a.ambient_drift_ut);
  EXPECT_EQ(b.ambient_drift_norm_ut, a.ambient_drift_norm_ut);
  EXPECT_EQ(b.tracking_rms_ut, 0.022);
  EXPECT_EQ(b.timing_error_p99_ms, 0.79);
  EXPECT_EQ(b.timing_error_max_ms, 1.83);
  EXPECT_EQ(b.time, a.time);
  ASSERT_TRUE(b.cage);
  EXPECT_EQ(b.cage->file, "/lab/cage.json");
  EXPECT_EQ(b.cage->time, a.cage->time);
  EXPECT_EQ(b.cage->earth_field_ut, a.cage->earth_field_ut);
  EXPECT_EQ(b.cage->drift_ut, a.cage->drift_ut);
  ASSERT_TRUE(b.calibration_check);
  EXPECT_EQ(b.calibration_check->file, "/lab/calibration.json");
  ASSERT_EQ(b.calibration_check->methods.size(), 2u);
  const auto& s = b.calibration_check->methods[0];
  EXPECT_EQ(s.method, "scalar");
  EXPECT_EQ(s.updates, 1803);
  EXPECT_EQ(s.rms_ut, a.calibration_check->methods[0].rms_ut);
  EXPECT_EQ(s.max_abs_ut, a.calibration_check->methods[0].max_abs_ut);
  EXPECT_EQ(s.rms_norm_ut, 0.26);
  EXPECT_EQ(s.heading_rms_deg, 0.3);
  EXPECT_EQ(s.heading_max_deg, 1.1);
  EXPECT_EQ(b.calibration_check->methods[1].method, "vector");
  EXPECT_TRUE(std::isnan(b.calibration_check->methods[1].heading_max_deg));
  // Without --cage and --calibration the file has neither block.
  PlaybackFile plain = a;
  plain.cage.reset();
  plain.calibration_check.reset();
  const PlaybackFile c = through_text(plain);
  EXPECT_FALSE(c.cage);
  EXPECT_FALSE(c.calibration_check);
}

TEST(RoundTrip, EarthFieldKeepsEveryField) {
  const EarthFieldFile a = test::sample_earth_field();
  const EarthFieldFile b = through_text(a);
  EXPECT_EQ(b.schema_version, kSchemaVersion);
  EXPECT_EQ(b.earth_field_ut, a.earth_field_ut);
  EXPECT_EQ(b.earth_field_sigma_ut, a.earth_field_sigma_ut);
  EXPECT_EQ(b.coil_matrix_ut_per_a, a.coil_matrix_ut_per_a);
  EXPECT_EQ(b.configured_matrix_ut_per_a, a.configured_matrix_ut_per_a);
  EXPECT_EQ(b.matrix_used, "estimated");
  EXPECT_EQ(b.reversal_current_a, 1.5);
  EXPECT_EQ(b.samples, 20);
  EXPECT_EQ(b.settle_s, 0.25);
  ASSERT_EQ(b.reversals.size(), 2u);
  EXPECT_EQ(b.reversals[1].axis, "x");
  EXPECT_EQ(b.reversals[1].current_a, -1.5);
  EXPECT_EQ(b.reversals[1].reference_ut, a.reversals[1].reference_ut);
  EXPECT_EQ(b.reversals[1].sem_ut, a.reversals[1].sem_ut);
  EXPECT_EQ(b.reversals[1].samples, 20);
  ASSERT_EQ(b.verification.size(), 2u);
  EXPECT_EQ(b.verification[1].target_ut, a.verification[1].target_ut);
  EXPECT_EQ(b.verification[1].measured_ut, a.verification[1].measured_ut);
  EXPECT_EQ(b.verification[1].error_ut, a.verification[1].error_ut);
  EXPECT_EQ(b.verification[1].current_a, a.verification[1].current_a);
  EXPECT_EQ(b.max_verification_error_ut, 0.014);
  ASSERT_EQ(b.checks.size(), 2u);
  EXPECT_EQ(b.checks[1].name, "verification");
  EXPECT_FALSE(b.checks[1].passed);
  EXPECT_EQ(b.checks[1].detail, a.checks[1].detail);
  EXPECT_EQ(b.time, a.time);
  EXPECT_EQ(json(b), json(a));
}

TEST(RoundTrip, CombineKeepsEveryMethodsKeys) {
  const CombineFile a = test::sample_combine();
  const CombineFile b = through_text(a);
  EXPECT_EQ(b.field_ut, 60.0);
  EXPECT_EQ(b.used_for_dataset, "three_orientation_average");
  ASSERT_EQ(b.methods.size(), 3u);
  const CombineMethodRecord& three = b.methods[0];
  EXPECT_EQ(three.samples, 1200);
  EXPECT_EQ(three.orientations, a.methods[0].orientations);
  EXPECT_EQ(three.residual_factor, a.methods[0].residual_factor);
  EXPECT_EQ(three.points_left_out, a.methods[0].points_left_out);
  EXPECT_EQ(three.offsets, a.methods[0].offsets);
  EXPECT_EQ(three.offsets_ut, a.methods[0].offsets_ut);
  EXPECT_EQ(three.offsets_sigma_ut, a.methods[0].offsets_sigma_ut);
  EXPECT_EQ(three.after_std_ut, 0.046);
  EXPECT_EQ(three.after_pp_ut, 0.241);
  EXPECT_EQ(three.residual_field_ut, a.methods[0].residual_field_ut);
  EXPECT_EQ(three.offset_bias_ut, a.methods[0].offset_bias_ut);
  EXPECT_FALSE(three.converged);
  EXPECT_FALSE(three.error);
  EXPECT_EQ(b.methods[1].error, a.methods[1].error);
  EXPECT_FALSE(b.methods[1].after_std_ut);
  EXPECT_EQ(b.methods[2].converged, true);
  EXPECT_EQ(b.methods[2].residual_sigma_ut, a.methods[2].residual_sigma_ut);
  EXPECT_FALSE(b.methods[2].orientations);
  EXPECT_EQ(b.residual_field_ut, a.residual_field_ut);
  EXPECT_EQ(b.residual_field_source, "joint_fit");
  EXPECT_EQ(json(b), json(a));
}

TEST(RoundTrip, CombineWithoutResidualFieldLeavesTheKeysOut) {
  CombineFile a = test::sample_combine();
  a.residual_field_ut.reset();
  a.residual_field_source.reset();
  const json j = a;
  EXPECT_FALSE(j.contains("residual_field_ut"));
  EXPECT_FALSE(j.contains("residual_field_source"));
  const CombineFile b = through_text(a);
  EXPECT_FALSE(b.residual_field_ut);
  EXPECT_FALSE(b.residual_field_source);
}

TEST(RoundTrip, RunKeepsEveryField) {
  const RunFile a = test::sample_run();
  const RunFile b = through_text(a);
  EXPECT_EQ(b.procedure.name, "skcube-preflight");
  EXPECT_EQ(b.procedure.path, a.procedure.path);
  EXPECT_EQ(b.procedure.hash, a.procedure.hash);
  EXPECT_EQ(b.config.path, a.config.path);
  EXPECT_EQ(b.config.hash, a.config.hash);
  EXPECT_EQ(b.metadata.satellite, "skCUBE");
  EXPECT_EQ(b.metadata.sensor, "HMC5883L");
  EXPECT_EQ(b.metadata.operator_name, "T. K.");
  ASSERT_EQ(b.instruments.size(), 3u);
  EXPECT_FALSE(b.instruments[0].identification);
  EXPECT_EQ(b.instruments[2].role, "reference");
  EXPECT_EQ(b.instruments[2].device, "/dev/pts/8");
  EXPECT_EQ(b.instruments[2].identification, "fluxgate FL3-100");
  EXPECT_EQ(b.started, a.started);
  EXPECT_EQ(b.ended, a.ended);
  EXPECT_EQ(b.outcome, "done");
  EXPECT_TRUE(b.resumed);
  EXPECT_TRUE(b.simulated);
  EXPECT_EQ(b.software.name, "helmcal");
  EXPECT_EQ(b.software.version, "0.1.0");
  EXPECT_EQ(json(b), json(a));
}

TEST(RoundTrip, RunKeepsItsAmbientPolicyAndOneWithoutItReadsAsBefore) {
  RunFile a = test::sample_run();
  EXPECT_FALSE(json(a).contains("ambient"));  // no monitor: no key, as before it existed
  EXPECT_FALSE(through_text(a).ambient.has_value());
  a.ambient = AmbientRef{"watch", 0.25};
  const RunFile b = through_text(a);
  ASSERT_TRUE(b.ambient.has_value());
  EXPECT_EQ(b.ambient->mode, "watch");
  EXPECT_DOUBLE_EQ(b.ambient->threshold_ut, 0.25);
}

TEST(RoundTrip, RunStillRunningHasEndedNull) {
  RunFile a = test::sample_run();
  a.ended.reset();
  a.outcome = "running";
  const json j = a;
  ASSERT_TRUE(j.contains("ended"));
  EXPECT_TRUE(j["ended"].is_null());
  EXPECT_FALSE(through_text(a).ended);
}

TEST(RoundTrip, SelfTestKeepsEveryField) {
  const SelfTestFile a = test::sample_self_test();
  const SelfTestFile b = through_text(a);
  EXPECT_TRUE(b.supported);
  EXPECT_TRUE(b.passed);
  EXPECT_EQ(b.positive_bias_counts, a.positive_bias_counts);
  EXPECT_EQ(b.negative_bias_counts, a.negative_bias_counts);
  EXPECT_EQ(b.detail, a.detail);
  EXPECT_EQ(b.time, a.time);
  EXPECT_EQ(json(b), json(a));
}

TEST(RoundTrip, UnsupportedSelfTestHasNoCounts) {
  SelfTestFile a;
  a.detail = "sensor /dev/pts/7 has no self test";
  a.time = "2026-12-16T06:00:05Z";
  const json j = a;
  EXPECT_FALSE(j.contains("positive_bias_counts"));
  const SelfTestFile b = through_text(a);
  EXPECT_FALSE(b.supported);
  EXPECT_FALSE(b.positive_bias_counts);
}

// A degenerate estimate is NaN: written as null (JSON has no NaN), read back as NaN, not refused.
TEST(RoundTrip, NonFiniteNumbersAreNullAndReadBackAsNaN) {
  EarthFieldFile a = test::sample_earth_field();
  a.earth_field_sigma_ut(1) = std::numeric_limits<double>::quiet_NaN();
  a.max_verification_error_ut = std::numeric_limits<double>::infinity();
  const json j = a;
  EXPECT_TRUE(j["earth_field_sigma_ut"][1].is_null());
  EXPECT_TRUE(j["max_verification_error_ut"].is_null());
  const EarthFieldFile b = through_text(a);
  EXPECT_TRUE(std::isnan(b.earth_field_sigma_ut(1)));
  EXPECT_EQ(b.earth_field_sigma_ut(0), a.earth_field_sigma_ut(0));
  EXPECT_TRUE(std::isnan(b.max_verification_error_ut));
}

// The other side of the golden keys: a file with a key renamed is refused by the reader, naming
// the key, so the report turns it into a note instead of showing the section without it.
TEST(RoundTrip, ARenamedKeyIsRefusedNamingIt) {
  auto refused = [](json j, const std::string& key, const auto& type_tag) {
    using File = std::decay_t<decltype(type_tag)>;
    json* parent = &j;
    std::string leaf = key;
    if (const auto dot = key.find('.'); dot != std::string::npos) {
      parent = &j[key.substr(0, dot)];
      leaf = key.substr(dot + 1);
    }
    (*parent)[leaf + "_renamed"] = (*parent)[leaf];
    parent->erase(leaf);
    try {
      (void)j.get<File>();
    } catch (const json::exception& e) {
      return std::string(e.what()).find("'" + leaf + "'") != std::string::npos;
    }
    return false;
  };
  EXPECT_TRUE(refused(json(test::sample_earth_field()), "earth_field_ut", EarthFieldFile{}));
  EXPECT_TRUE(refused(json(test::sample_earth_field()), "checks", EarthFieldFile{}));
  EXPECT_TRUE(refused(json(test::sample_combine()), "used_for_dataset", CombineFile{}));
  EXPECT_TRUE(refused(json(test::sample_run()), "metadata.sensor", RunFile{}));
  EXPECT_TRUE(refused(json(test::sample_run()), "outcome", RunFile{}));
  EXPECT_TRUE(refused(json(test::sample_self_test()), "passed", SelfTestFile{}));
}

TEST(RoundTrip, AListThatIsNotAListIsRefused) {
  json j = test::sample_earth_field();
  j["verification"] = 7;
  EXPECT_THROW((void)j.get<EarthFieldFile>(), json::exception);
  j = test::sample_earth_field();
  j["earth_field_ut"] = json::array({1.0, 2.0});
  EXPECT_THROW((void)j.get<EarthFieldFile>(), json::exception);
}

}  // namespace
}  // namespace helmcal::runfolder
