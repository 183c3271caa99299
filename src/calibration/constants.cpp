#include "calibration/constants.hpp"

#include <array>

namespace helmcal::calibration {

ParameterVector Constants::to_vector() const {
  ParameterVector p;
  p << C, B, A, O_yx, O_zy, O_zx;
  return p;
}

Constants Constants::from_vector(const ParameterVector& p) {
  Constants c;
  c.C = p.segment<3>(0);
  c.B = p.segment<3>(3);
  c.A = p.segment<3>(6);
  c.O_yx = p(9);
  c.O_zy = p(10);
  c.O_zx = p(11);
  return c;
}

Constants Constants::paper_table1() {
  Constants c;
  c.C = Vec3(0.0020, 0.0015, 0.0079);
  c.B = Vec3(1.0193, 1.1066, 1.1037);
  c.A = Vec3(-0.4535, -0.0300, 0.0641);
  c.O_yx = 0.0992;
  c.O_zy = -0.0118;
  c.O_zx = -0.0165;
  return c;
}

const char* parameter_name(int index) {
  static constexpr std::array<const char*, kParameterCount> names{
      "Cx", "Cy", "Cz", "Bx", "By", "Bz", "Ax", "Ay", "Az", "Oyx", "Ozy", "Ozx"};
  return (index >= 0 && index < kParameterCount) ? names[index] : "?";
}

}  // namespace helmcal::calibration
