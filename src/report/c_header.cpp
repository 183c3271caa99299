#include "report/c_header.hpp"

#include <cstdio>
#include <sstream>

#include "common/version.hpp"

namespace helmcal::report {
namespace {

// 17 significant digits: the double survives the trip through the text exactly.
std::string c_double(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  std::string s = buf;
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // keep it a double literal
  return s;
}

// Comment text must not close the comment early.
std::string comment_safe(std::string s) {
  for (std::size_t at; (at = s.find("*/")) != std::string::npos;) s.replace(at, 2, "* /");
  for (char& c : s) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return s;
}

}  // namespace

std::string c_header(const calibration::Constants& k, double field_ut, const CHeaderInfo& info) {
  std::ostringstream h;
  h << "/* calibration.h: magnetometer calibration written by helmcal " << version() << ".\n";
  if (!info.satellite.empty()) h << " * Satellite: " << comment_safe(info.satellite) << "\n";
  if (!info.sensor.empty()) h << " * Sensor: " << comment_safe(info.sensor) << "\n";
  if (!info.source.empty()) h << " * From: " << comment_safe(info.source) << "\n";
  h << " *\n"
       " * Inverse model of Kliment et al., Acta Phys. Pol. A 131, 1129 (2016), eq. (2.1), on the\n"
       " * field normalised by HELMCAL_FIELD_UT:\n"
       " *   x~ = Cx x^3 + Bx x + Ax\n"
       " *   y~ = Cy y^3 + By y + Ay + Oyx x\n"
       " *   z~ = Cz z^3 + Bz z + Az + Ozy y + Ozx x\n"
       " *\n"
       " * Units: helmcal_correct_ut() takes the raw reading in microtesla (uT), sensor frame, i.e.\n"
       " * the register value divided by the gain in LSB/Gauss and multiplied by 100, and returns\n"
       " * the corrected field in uT. helmcal_correct_normalised() works in the normalised units of\n"
       " * the constants (field / HELMCAL_FIELD_UT). Both are C99, reentrant and allocate nothing.\n"
       " */\n"
       "#ifndef HELMCAL_CALIBRATION_H\n"
       "#define HELMCAL_CALIBRATION_H\n\n";
  h << "/* Field magnitude the calibration was made at (uT): the unit of normalisation. */\n";
  h << "#define HELMCAL_FIELD_UT " << c_double(field_ut) << "\n\n";
  h << "/* Linearity C, scale B, offset A per axis x, y, z (normalised); orthogonality O. */\n";
  h << "static const double helmcal_C[3] = {" << c_double(k.C.x()) << ", " << c_double(k.C.y())
    << ", " << c_double(k.C.z()) << "};\n";
  h << "static const double helmcal_B[3] = {" << c_double(k.B.x()) << ", " << c_double(k.B.y())
    << ", " << c_double(k.B.z()) << "};\n";
  h << "static const double helmcal_A[3] = {" << c_double(k.A.x()) << ", " << c_double(k.A.y())
    << ", " << c_double(k.A.z()) << "};\n";
  h << "static const double helmcal_O_yx = " << c_double(k.O_yx) << ";\n";
  h << "static const double helmcal_O_zy = " << c_double(k.O_zy) << ";\n";
  h << "static const double helmcal_O_zx = " << c_double(k.O_zx) << ";\n\n";
  h << "/* in[3], out[3]: normalised units. in and out may be the same array. */\n"
       "static inline void helmcal_correct_normalised(const double in[3], double out[3])\n"
       "{\n"
       "    const double x = in[0], y = in[1], z = in[2];\n"
       "    out[0] = helmcal_C[0] * x * x * x + helmcal_B[0] * x + helmcal_A[0];\n"
       "    out[1] = helmcal_C[1] * y * y * y + helmcal_B[1] * y + helmcal_A[1] + helmcal_O_yx * x;\n"
       "    out[2] = helmcal_C[2] * z * z * z + helmcal_B[2] * z + helmcal_A[2] + helmcal_O_zy * y\n"
       "           + helmcal_O_zx * x;\n"
       "}\n\n"
       "/* raw_ut[3]: the sensor's reading in uT; corrected_ut[3]: the corrected field in uT. */\n"
       "static inline void helmcal_correct_ut(const double raw_ut[3], double corrected_ut[3])\n"
       "{\n"
       "    double n[3];\n"
       "    n[0] = raw_ut[0] / HELMCAL_FIELD_UT;\n"
       "    n[1] = raw_ut[1] / HELMCAL_FIELD_UT;\n"
       "    n[2] = raw_ut[2] / HELMCAL_FIELD_UT;\n"
       "    helmcal_correct_normalised(n, n);\n"
       "    corrected_ut[0] = n[0] * HELMCAL_FIELD_UT;\n"
       "    corrected_ut[1] = n[1] * HELMCAL_FIELD_UT;\n"
       "    corrected_ut[2] = n[2] * HELMCAL_FIELD_UT;\n"
       "}\n\n"
       "#endif /* HELMCAL_CALIBRATION_H */\n";
  return h.str();
}

}  // namespace helmcal::report
