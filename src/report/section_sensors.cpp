// sensors.json and sensors/NAME/: every sensor of the campaign with its fit, and what the coils'
// field departs at its place from the centre's, beside the fit's residual, as an error budget.
#include <sstream>

#include "report/html_sections.hpp"
#include "report/html_text.hpp"

namespace helmcal::report::html {

namespace {

std::string fixed(double v, int decimals) { return signed_fixed(v, decimals); }

std::string verdict_cell(const calibration::Verdict& v) {
  return std::string("<td class=\"") + (v.accepted ? "pass\">accepted" : "fail\">REJECTED") + "</td>";
}

}  // namespace

std::string sensors_section(const RunView& view) {
  std::ostringstream h;
  h << "<p>The campaign calibrated " << view.sensors.size() << (view.sensors.size() == 1 ? " sensor" : " sensors")
    << " in the same sweeps; the first is the primary, whose calibration is the run's calibration.json. "
       "Each sensor's own files are in sensors/NAME/.</p>";
  h << "<table><tr><th>sensor</th><th>type</th><th>device</th><th>mounting</th><th>position (m)</th>"
       "<th>self-test</th><th>scalar after std (uT)</th><th>noise floor (uT)</th><th>scalar verdict</th>"
       "<th>vector rotation (deg)</th><th>vector rms (uT)</th><th>coils' field departure at its place</th></tr>";
  for (const SensorView& s : view.sensors) {
    const runfolder::SensorEntry& e = s.entry;
    h << "<tr><td>" << esc(e.name) << (e.left_out.empty() ? "" : " <span class=\"fail\">(" + esc(e.left_out) + ")</span>")
      << "</td><td>" << esc(e.type) << "</td><td>" << esc(e.device) << "</td><td>" << esc(e.mounting) << "</td><td>"
      << (e.position_m ? vector_text(*e.position_m, 3) : "centre") << "</td>";
    if (s.self_test) {
      h << "<td class=\"" << (s.self_test->passed ? "pass\">passed" : (s.self_test->supported ? "fail\">FAILED" : "\">none"))
        << "</td>";
    } else {
      h << "<td>not run</td>";
    }
    if (s.calibration) {
      const calibration::CalibrationReport& c = *s.calibration;
      h << "<td>" << fixed(c.after.std_ut, 3) << "</td><td>" << fixed(c.noise_floor_ut, 3) << "</td>"
        << verdict_cell(c.verdict);
      if (c.vector) {
        h << "<td>" << fixed(c.vector->rotation_angle_deg, 3) << "</td><td>" << fixed(c.vector->metrics.rms_ut, 3)
          << "</td>";
      } else {
        h << "<td>no vector fit</td><td></td>";
      }
    } else {
      h << "<td colspan=\"5\">no calibration</td>";
    }
    if (e.coil_field_departure && e.coil_field_error_ut) {
      h << "<td>" << fixed(*e.coil_field_departure * 1e6, 0) << " ppm = " << fixed(*e.coil_field_error_ut, 4)
        << " uT at the sweep field</td>";
    } else {
      h << "<td>" << (view.coil_geometry.empty() ? "no coils.geometry in the lab config" : "at the centre") << "</td>";
    }
    h << "</tr>";
  }
  h << "</table>";
  if (!view.coil_geometry.empty()) {
    h << "<p class=\"notes\">Coil geometry: " << esc(view.coil_geometry)
      << ". The departure is the Biot–Savart field of the coils at the sensor's place against the field at the "
         "centre, which is what the coil matrix and the reference measure; it is an error the fit cannot tell "
         "from the sensor's own, to compare with the sensor's residual.</p>";
  }
  return h.str();
}

std::string alignment_section(const runfolder::AlignmentFile& a) {
  std::ostringstream h;
  h << "<p>How the sensors are rotated against each other, from their vector fits in the same sweeps: "
       "R<sub>ab</sub> = R<sub>a</sub><sup>T</sup> R<sub>b</sub> takes a vector in b's frame to a's (v<sub>a</sub> = "
       "R<sub>ab</sub> v<sub>b</sub>), with its 1-sigma about a's axes. Errors the two fits share (of the coil "
       "matrix, of the fixture's orientation) cancel in it. The residual is |v<sub>a</sub> − v<sub>b</sub>| "
       "between the two corrected fields at the points both measured: what neither fit explains, such as a "
       "field that differs between the two places. alignment.h has each R<sub>ab</sub> for the flight "
       "software.</p>";
  h << "<table><tr><th>a</th><th>b</th><th>angle (deg)</th><th>axis (in a)</th><th>1-sigma about a's x, y, z "
       "(deg)</th><th>residual rms (uT)</th><th>residual max (uT)</th><th>points</th></tr>";
  for (const runfolder::AlignmentPairRecord& p : a.pairs) {
    h << "<tr><td>" << esc(p.sensor_a) << "</td><td>" << esc(p.sensor_b) << "</td><td>" << fixed(p.angle_deg, 4)
      << "</td><td>" << vector_text(p.axis, 4) << "</td><td>" << vector_text(p.sigma_deg, 4) << "</td><td>"
      << fixed(p.residual_rms_ut, 4) << "</td><td>" << fixed(p.residual_max_ut, 4) << "</td><td>"
      << p.residual_ut.size() << "</td></tr>";
  }
  h << "</table>";
  // Each R_ab in full: its off-diagonal terms are the small angles, so six decimals.
  for (const runfolder::AlignmentPairRecord& p : a.pairs) {
    h << "<table class=\"grid\"><caption>R " << esc(p.sensor_a) << " ← " << esc(p.sensor_b) << "</caption>";
    for (int i = 0; i < 3; ++i) {
      h << "<tr>";
      for (int j = 0; j < 3; ++j) h << "<td>" << fixed(p.rotation(i, j), 6) << "</td>";
      h << "</tr>";
    }
    h << "</table>";
  }
  return h.str();
}

}  // namespace helmcal::report::html
