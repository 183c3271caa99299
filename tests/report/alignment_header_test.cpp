#include "report/alignment_header.hpp"

#include <gtest/gtest.h>

#include <map>
#include <random>
#include <stdexcept>

#include "calibration/rotation.hpp"
#include "c_program.hpp"
#include "report/c_header.hpp"

// A namespace of its own: the test target is one translation unit (unity build).
namespace helmcal::report::alignment_header_test {
namespace {

using calibration::AlignmentSensor;
using calibration::Vec3;

std::vector<calibration::RelativeAlignment> three_sensors() {
  const Eigen::Matrix3d c = Vec3(1e-8, 2e-8, 3e-8).asDiagonal();
  return calibration::relative_alignments(
      {AlignmentSensor{"adcs", calibration::rotation_exp(Vec3(0.0175, 0.0, 0.0)), c, {}},
       AlignmentSensor{"Payload", calibration::rotation_exp(Vec3(0.0, -0.0436, 0.0)), c, {}},
       AlignmentSensor{"boom2", calibration::rotation_exp(Vec3(0.3, 1.2, -2.0)), c, {}}});
}

std::vector<Vec3> random_vectors(int n) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-70.0, 70.0);
  std::vector<Vec3> v;
  for (int i = 0; i < n; ++i) v.emplace_back(u(rng), u(rng), u(rng));
  return v;
}

// Compiled beside two prefixed calibration.h (one translation unit), every pair's function must
// give R_ab v to the last digits.
TEST(AlignmentHeader, CompilesBesideTheSensorsHeadersAndRotatesAsTheCore) {
  const auto pairs = three_sensors();
  CHeaderInfo ia, ib;
  ia.prefix = "adcs";
  ib.prefix = "payload";
  const auto k = calibration::Constants::paper_table1();
  const std::map<std::string, std::string> headers = {
      {"a_adcs.h", c_header(k, 50.0, ia)},
      {"b_payload.h", c_header(k, 50.0, ib)},
      {"c_alignment.h", alignment_c_header(pairs, "runs/x/alignment.json")}};
  const auto in = random_vectors(200);
  const auto out = test::run_c_functions(
      headers, {"helmcal_rotate_adcs_payload", "helmcal_rotate_adcs_boom2", "helmcal_rotate_payload_boom2"},
      in);
  ASSERT_EQ(out.size(), 3u);
  for (std::size_t p = 0; p < 3; ++p) {
    ASSERT_EQ(out[p].size(), in.size()) << "pair " << p;
    for (std::size_t i = 0; i < in.size(); ++i) {
      const Vec3 expected = pairs[p].rotation * in[i];
      EXPECT_LE((out[p][i] - expected).norm(), 1e-12 * (1.0 + expected.norm())) << "pair " << p;
    }
  }
}

TEST(AlignmentHeader, CarriesAngleAndSigmaAndMatrixRowMajor) {
  auto pairs = three_sensors();
  pairs[0].rotation << 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0;  // to see the order only
  pairs[0].angle_deg = 2.5;
  pairs[0].sigma_deg = Vec3(0.01, 0.02, 0.03);
  pairs[1].sigma_deg.x() = std::numeric_limits<double>::quiet_NaN();
  const std::string h = alignment_c_header(pairs, "from */ here");
  EXPECT_NE(h.find("static const double HELMCAL_R_ADCS_PAYLOAD[3][3] = {\n    {1.0, 2.0, 3.0},\n"
                   "    {4.0, 5.0, 6.0},\n    {7.0, 8.0, 9.0}\n};"),
            std::string::npos)
      << h;
  EXPECT_NE(h.find("#define HELMCAL_R_ADCS_PAYLOAD_ANGLE_DEG 2.5\n"), std::string::npos);
  EXPECT_NE(h.find("#define HELMCAL_R_ADCS_PAYLOAD_SIGMA_Y_DEG 0.02\n"), std::string::npos);
  EXPECT_EQ(h.find("HELMCAL_R_ADCS_BOOM2_SIGMA"), std::string::npos);  // not known: no macro
  EXPECT_NE(h.find("HELMCAL_R_PAYLOAD_BOOM2_SIGMA_Z_DEG"), std::string::npos);
  EXPECT_EQ(h.find("from */ here"), std::string::npos);
  pairs[0].sensor_b = "pay load";
  EXPECT_THROW(alignment_c_header(pairs, ""), std::invalid_argument);
}

}  // namespace
}  // namespace helmcal::report::alignment_header_test
