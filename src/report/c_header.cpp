#include "report/c_header.hpp"

#include <cctype>
#include <sstream>
#include <stdexcept>

#include "common/version.hpp"
#include "report/c_text.hpp"

namespace helmcal::report {
namespace {

// The vector method's block: its constants, R and helmcal_apply_vector().
std::string vector_block(const calibration::VectorReport& v) {
  const calibration::Constants& k = v.fit.constants;
  std::ostringstream h;
  auto triple = [&](const char* name, const calibration::Vec3& a) {
    h << "static const double " << name << "[3] = {" << c_double(a.x()) << ", " << c_double(a.y())
      << ", " << c_double(a.z()) << "};\n";
  };
  h << "/* The vector method (helmcal calibrate --method vector): its own constants (same model,\n"
       " * same units) and the rotation R from the sensor frame to the fixture (body) frame.\n"
       " * R is " << c_double(v.rotation_angle_deg) << " deg about its axis. */\n";
  triple("helmcal_vector_C", k.C);
  triple("helmcal_vector_B", k.B);
  triple("helmcal_vector_A", k.A);
  h << "static const double helmcal_vector_O_yx = " << c_double(k.O_yx) << ";\n";
  h << "static const double helmcal_vector_O_zy = " << c_double(k.O_zy) << ";\n";
  h << "static const double helmcal_vector_O_zx = " << c_double(k.O_zx) << ";\n";
  h << "static const double helmcal_R[3][3] = {\n";
  for (int i = 0; i < 3; ++i)
    h << "    {" << c_double(v.rotation(i, 0)) << ", " << c_double(v.rotation(i, 1)) << ", "
      << c_double(v.rotation(i, 2)) << "}" << (i < 2 ? "," : "") << "\n";
  h << "};\n\n";
  h << "/* raw_ut[3]: the sensor's reading in uT, sensor frame; fixture_ut[3]: the field in uT in\n"
       " * the fixture (body) frame, R . (F . model(raw / F)). raw_ut and fixture_ut may be the same\n"
       " * array. */\n"
       "static inline void helmcal_apply_vector(const double raw_ut[3], double fixture_ut[3])\n"
       "{\n"
       "    const double x = raw_ut[0] / HELMCAL_FIELD_UT, y = raw_ut[1] / HELMCAL_FIELD_UT,\n"
       "                 z = raw_ut[2] / HELMCAL_FIELD_UT;\n"
       "    double g[3];\n"
       "    int i;\n"
       "    g[0] = helmcal_vector_C[0] * x * x * x + helmcal_vector_B[0] * x + helmcal_vector_A[0];\n"
       "    g[1] = helmcal_vector_C[1] * y * y * y + helmcal_vector_B[1] * y + helmcal_vector_A[1]\n"
       "         + helmcal_vector_O_yx * x;\n"
       "    g[2] = helmcal_vector_C[2] * z * z * z + helmcal_vector_B[2] * z + helmcal_vector_A[2]\n"
       "         + helmcal_vector_O_zy * y + helmcal_vector_O_zx * x;\n"
       "    for (i = 0; i < 3; ++i)\n"
       "        fixture_ut[i] = (helmcal_R[i][0] * g[0] + helmcal_R[i][1] * g[1] + helmcal_R[i][2] * g[2])\n"
       "                      * HELMCAL_FIELD_UT;\n"
       "}\n\n";
  return h.str();
}

// `text` with the prefix after every helmcal_ and HELMCAL_ (helmcal_adcs_, HELMCAL_ADCS_). Only
// the header's own text goes through here, never the operator's, whose words stay as written.
std::string with_prefix(const std::string& text, const std::string& prefix) {
  if (prefix.empty()) return text;
  if (!c_identifier_part(prefix))
    throw std::invalid_argument("c_header: the prefix '" + prefix +
                                "' is not part of a C identifier (letters, digits, _)");
  std::string lower = prefix, upper = prefix;
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  std::string out;
  out.reserve(text.size() + text.size() / 8);
  for (std::size_t i = 0; i < text.size();) {
    if (text.compare(i, 8, "helmcal_") == 0) {
      out += "helmcal_" + lower + "_";
      i += 8;
    } else if (text.compare(i, 8, "HELMCAL_") == 0) {
      out += "HELMCAL_" + upper + "_";
      i += 8;
    } else {
      out += text[i++];
    }
  }
  return out;
}

}  // namespace

std::string c_header(const calibration::Constants& k, double field_ut, const CHeaderInfo& info,
                     const calibration::VectorReport* vector) {
  std::ostringstream intro;
  intro << "/* calibration.h: magnetometer calibration written by helmcal " << version() << ".\n";
  if (!info.satellite.empty()) intro << " * Satellite: " << comment_safe(info.satellite) << "\n";
  if (!info.sensor.empty()) intro << " * Sensor: " << comment_safe(info.sensor) << "\n";
  if (!info.source.empty()) intro << " * From: " << comment_safe(info.source) << "\n";
  std::ostringstream h;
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
       "}\n\n";
  if (vector) h << vector_block(*vector);
  h << "#endif /* HELMCAL_CALIBRATION_H */\n";
  // The operator's text (intro) is never renamed: only the identifiers the header defines.
  return intro.str() + with_prefix(h.str(), info.prefix);
}

}  // namespace helmcal::report
