#include "report/c_header.hpp"

#include <gtest/gtest.h>

#include <map>
#include <random>
#include <stdexcept>
#include <sstream>

#include "calibration/inverse_model.hpp"
#include "calibration/rotation.hpp"
#include "calibration/vector_fit.hpp"
#include "c_program.hpp"
#include "report_test_support.hpp"

namespace helmcal::report {
namespace {

// Compiles calibration.h into a small C99 program that reads raw vectors (uT) on stdin and prints
// the corrected ones, then compares them to calibration::correct on many vectors.
std::vector<calibration::Vec3> run_c_program(const std::string& header, double field_ut,
                                             const std::vector<calibration::Vec3>& raw_ut,
                                             const std::string& function) {
  test::TempDir dir("c-header");
  test::write_text(dir.path() / "calibration.h", header);
  test::write_text(dir.path() / "main.c",
                   "#include <stdio.h>\n#include \"calibration.h\"\n"
                   "int main(void) {\n  double in[3], out[3];\n"
                   "  while (scanf(\"%lf %lf %lf\", &in[0], &in[1], &in[2]) == 3) {\n"
                   "    " + function + "(in, out);\n"
                   "    printf(\"%.17g %.17g %.17g\\n\", out[0], out[1], out[2]);\n  }\n  return 0;\n}\n");
  const auto compile = test_support::run_shell("cc -std=c99 -Wall -Wextra -pedantic -Werror -O2 -o " +
                                         test::quoted(dir.path() / "apply") + " " +
                                         test::quoted(dir.path() / "main.c") + " -lm");
  EXPECT_EQ(compile.exit_code, 0) << compile.output;
  std::ostringstream input;
  input.precision(17);
  for (const auto& v : raw_ut) input << v.x() << " " << v.y() << " " << v.z() << "\n";
  test::write_text(dir.path() / "in.txt", input.str());
  const auto run = test_support::run_shell(test::quoted(dir.path() / "apply") + " < " +
                                     test::quoted(dir.path() / "in.txt"));
  EXPECT_EQ(run.exit_code, 0) << run.output;
  std::istringstream output(run.output);
  std::vector<calibration::Vec3> out;
  double x, y, z;
  while (output >> x >> y >> z) out.emplace_back(x, y, z);
  (void)field_ut;
  return out;
}

calibration::Constants odd_constants() {
  // Not the paper's: every constant non-zero and with many digits, so a lost digit shows.
  calibration::Constants k;
  k.C = {0.0123456789012345, 0.00098765432109876, 0.0314159265358979};
  k.B = {0.97531864208642, 1.1234567890123, 1.0499999999999};
  k.A = {-0.45351234567, 0.0299887766, -0.0641123456789};
  k.O_yx = 0.0992000000001;
  k.O_zy = -0.0118765;
  k.O_zx = -0.01650000123;
  return k;
}

std::vector<calibration::Vec3> random_vectors_ut(int n) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-90.0, 90.0);
  std::vector<calibration::Vec3> v;
  for (int i = 0; i < n; ++i) v.emplace_back(u(rng), u(rng), u(rng));
  v.emplace_back(0.0, 0.0, 0.0);
  return v;
}

TEST(CHeader, MatchesTheCalibrationCoreInMicrotesla) {
  const double field_ut = 48.5;
  const auto k = odd_constants();
  const auto raw = random_vectors_ut(2000);
  const auto out = run_c_program(c_header(k, field_ut, {"skCUBE", "HMC5883L", "test", ""}), field_ut,
                                 raw, "helmcal_correct_ut");
  ASSERT_EQ(out.size(), raw.size());
  for (std::size_t i = 0; i < raw.size(); ++i) {
    const calibration::Vec3 expected = calibration::correct(k, raw[i] / field_ut) * field_ut;
    EXPECT_LE((out[i] - expected).norm(), 1e-12 * (1.0 + expected.norm())) << "vector " << i;
  }
}

TEST(CHeader, NormalisedFunctionMatchesTheCore) {
  const auto k = calibration::Constants::paper_table1();
  std::vector<calibration::Vec3> raw;
  for (const auto& v : random_vectors_ut(500)) raw.push_back(v / 60.0);
  const auto out = run_c_program(c_header(k, 60.0), 60.0, raw, "helmcal_correct_normalised");
  ASSERT_EQ(out.size(), raw.size());
  for (std::size_t i = 0; i < raw.size(); ++i) {
    EXPECT_LE((out[i] - calibration::correct(k, raw[i])).norm(), 1e-14) << "vector " << i;
  }
}

TEST(CHeader, StatesUnitsAndKeepsCommentsClosed) {
  const std::string h = c_header(calibration::Constants::paper_table1(), 60.0, {"sat */ x", "", "", ""});
  EXPECT_NE(h.find("#define HELMCAL_FIELD_UT 60.0"), std::string::npos);
  EXPECT_NE(h.find("microtesla (uT)"), std::string::npos);
  EXPECT_NE(h.find("static inline void helmcal_correct_ut"), std::string::npos);
  EXPECT_EQ(h.find("sat */ x"), std::string::npos);  // would end the comment early
}


// Two sensors' headers, each with its own prefix, in one translation unit: they must compile
// together (no identifier or include guard defined twice) and each compute its own sensor's field.
TEST(CHeader, TwoPrefixedHeadersCompileTogetherAndEachAppliesItsOwnSensor) {
  const double field_a = 48.5, field_b = 55.0;
  calibration::VectorReport va, vb;
  va.fit.constants = odd_constants();
  va.rotation = calibration::rotation_exp(calibration::Vec3(0.0174, 0.0, 0.0));
  vb.fit.constants = calibration::Constants::paper_table1();
  vb.rotation = calibration::rotation_exp(calibration::Vec3(0.0, -0.0436, 0.0));
  CHeaderInfo ia{"skCUBE", "HMC5883L", "a", "adcs"}, ib{"skCUBE", "LIS3MDL", "b", "payload"};
  const std::map<std::string, std::string> headers = {
      {"adcs.h", c_header(va.fit.constants, field_a, ia, &va)},
      {"payload.h", c_header(vb.fit.constants, field_b, ib, &vb)}};
  const auto raw = random_vectors_ut(300);
  const auto out = test::run_c_functions(
      headers,
      {"helmcal_adcs_correct_ut", "helmcal_payload_correct_ut", "helmcal_adcs_apply_vector",
       "helmcal_payload_apply_vector"},
      raw);
  ASSERT_EQ(out.size(), 4u);
  for (const auto& f : out) ASSERT_EQ(f.size(), raw.size());
  for (std::size_t i = 0; i < raw.size(); ++i) {
    const calibration::Vec3 ca = calibration::correct(va.fit.constants, raw[i] / field_a) * field_a;
    const calibration::Vec3 cb = calibration::correct(vb.fit.constants, raw[i] / field_b) * field_b;
    const calibration::Vec3 fa =
        calibration::apply_vector(va.fit.constants, va.rotation, raw[i] / field_a) * field_a;
    const calibration::Vec3 fb =
        calibration::apply_vector(vb.fit.constants, vb.rotation, raw[i] / field_b) * field_b;
    EXPECT_LE((out[0][i] - ca).norm(), 1e-12 * (1.0 + ca.norm())) << "vector " << i;
    EXPECT_LE((out[1][i] - cb).norm(), 1e-12 * (1.0 + cb.norm())) << "vector " << i;
    EXPECT_LE((out[2][i] - fa).norm(), 1e-12 * (1.0 + fa.norm())) << "vector " << i;
    EXPECT_LE((out[3][i] - fb).norm(), 1e-12 * (1.0 + fb.norm())) << "vector " << i;
  }
}

// The prefix changes the identifiers and nothing else; the operator's words keep theirs.
TEST(CHeader, PrefixRenamesOnlyTheHeadersOwnIdentifiers) {
  calibration::VectorReport v;
  v.fit.constants = odd_constants();
  const CHeaderInfo plain{"sat", "helmcal_sensor", "runs/HELMCAL_x", ""};
  CHeaderInfo prefixed = plain;
  prefixed.prefix = "AdCs";
  const std::string a = c_header(v.fit.constants, 50.0, plain, &v);
  std::string b = c_header(v.fit.constants, 50.0, prefixed, &v);
  EXPECT_NE(b.find("#ifndef HELMCAL_ADCS_CALIBRATION_H"), std::string::npos);
  EXPECT_NE(b.find("#define HELMCAL_ADCS_FIELD_UT 50.0"), std::string::npos);
  EXPECT_NE(b.find("static inline void helmcal_adcs_apply_vector("), std::string::npos);
  EXPECT_NE(b.find("Sensor: helmcal_sensor\n"), std::string::npos);
  EXPECT_NE(b.find("From: runs/HELMCAL_x\n"), std::string::npos);
  for (const std::string& from : {std::string("helmcal_adcs_"), std::string("HELMCAL_ADCS_")})
    for (std::size_t at; (at = b.find(from)) != std::string::npos;)
      b.replace(at, from.size(), from.substr(0, 8));
  EXPECT_EQ(b, a);
  prefixed.prefix = "ad cs";
  EXPECT_THROW(c_header(v.fit.constants, 50.0, prefixed, &v), std::invalid_argument);
}

}  // namespace
}  // namespace helmcal::report
