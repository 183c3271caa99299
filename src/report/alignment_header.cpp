#include "report/alignment_header.hpp"

#include <cctype>
#include <sstream>
#include <stdexcept>

#include "common/version.hpp"
#include "report/c_text.hpp"

namespace helmcal::report {
namespace {

std::string checked(const std::string& sensor) {
  if (!c_identifier_part(sensor))
    throw std::invalid_argument("alignment_c_header: the sensor name '" + sensor +
                                "' is not a C identifier (letters, digits, _)");
  return sensor;
}

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string pair_block(const calibration::RelativeAlignment& p) {
  const std::string a = checked(p.sensor_a), b = checked(p.sensor_b);
  const std::string name = "HELMCAL_R_" + upper(a) + "_" + upper(b);
  const std::string function = "helmcal_rotate_" + lower(a) + "_" + lower(b);
  std::ostringstream h;
  h << "/* " << a << " <- " << b << ": a vector in " << b << "'s frame, in " << a << "'s frame.\n"
    << " * " << c_double(p.angle_deg) << " deg about (" << c_double(p.axis.x()) << ", "
    << c_double(p.axis.y()) << ", " << c_double(p.axis.z()) << ") in " << a << "'s frame.\n";
  if (p.sigma_deg.allFinite())
    h << " * 1-sigma about " << a << "'s x, y, z: " << c_double(p.sigma_deg.x()) << ", "
      << c_double(p.sigma_deg.y()) << ", " << c_double(p.sigma_deg.z()) << " deg.\n";
  else
    h << " * 1-sigma: not known (a vector fit could not tell its rotation); no _SIGMA_ macros.\n";
  if (!p.residual.per_point_ut.empty())
    h << " * The two sensors' corrected fields differ by " << c_double(p.residual.rms_ut)
      << " uT rms, " << c_double(p.residual.max_ut) << " uT at most, over "
      << p.residual.per_point_ut.size() << " points.\n";
  h << " */\n";
  h << "#define " << name << "_ANGLE_DEG " << c_double(p.angle_deg) << "\n";
  if (p.sigma_deg.allFinite()) {
    const char* axes[3] = {"X", "Y", "Z"};
    for (int i = 0; i < 3; ++i)
      h << "#define " << name << "_SIGMA_" << axes[i] << "_DEG " << c_double(p.sigma_deg(i)) << "\n";
  }
  h << "static const double " << name << "[3][3] = {\n";
  for (int i = 0; i < 3; ++i)
    h << "    {" << c_double(p.rotation(i, 0)) << ", " << c_double(p.rotation(i, 1)) << ", "
      << c_double(p.rotation(i, 2)) << "}" << (i < 2 ? "," : "") << "\n";
  h << "};\n\n";
  h << "/* in_b[3]: a vector in " << b << "'s frame; out_a[3]: the same vector in " << a
    << "'s frame. in_b and out_a may be the same array. */\n"
    << "static inline void " << function << "(const double in_b[3], double out_a[3])\n"
    << "{\n"
    << "    const double x = in_b[0], y = in_b[1], z = in_b[2];\n"
    << "    int i;\n"
    << "    for (i = 0; i < 3; ++i)\n"
    << "        out_a[i] = " << name << "[i][0] * x + " << name << "[i][1] * y + " << name
    << "[i][2] * z;\n"
    << "}\n\n";
  return h.str();
}

}  // namespace

std::string alignment_c_header(const std::vector<calibration::RelativeAlignment>& pairs,
                               const std::string& source) {
  std::ostringstream h;
  h << "/* alignment.h: how the magnetometers are rotated against each other, written by helmcal "
    << version() << ".\n";
  if (!source.empty()) h << " * From: " << comment_safe(source) << "\n";
  h << " *\n"
       " * From each sensor's vector calibration R_s (sensor -> fixture), in the same campaign:\n"
       " * R_ab = R_a^T R_b takes a vector in sensor b's frame to sensor a's. The 1-sigma carries\n"
       " * both fits' noise; errors the two fits share (the coil matrix, the fixture orientation)\n"
       " * cancel in R_ab. C99, reentrant, allocates nothing.\n"
       " */\n"
       "#ifndef HELMCAL_ALIGNMENT_H\n"
       "#define HELMCAL_ALIGNMENT_H\n\n";
  for (const calibration::RelativeAlignment& p : pairs) h << pair_block(p);
  h << "#endif /* HELMCAL_ALIGNMENT_H */\n";
  return h.str();
}

}  // namespace helmcal::report
