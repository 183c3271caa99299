#include "hardware/sim/sim_element.hpp"

#include <Eigen/Geometry>
#include <numbers>

#include "calibration/inverse_model.hpp"

namespace helmcal::sim {

Vec3 sensed_field_ut(const World& world, const calibration::Constants& truth, const Mat3& mounting,
                     const Vec3& position_m, double truth_field_ut) {
  // The world's field is in the fixture frame; the element, mounted rotated, sees it turned back.
  const Vec3 f = mounting.transpose() * world.field_in_sensor_frame_at_ut(position_m);
  return calibration::distort(truth, f / truth_field_ut) * truth_field_ut;
}

void read_truth(const yaml::Section& f, calibration::Constants& out) {
  if (!f.has("truth")) return;
  const YAML::Node t = f.get("truth");
  if (t.IsScalar() && t.Scalar() == "paper_table1") {
    out = calibration::Constants::paper_table1();
    return;
  }
  if (t.IsScalar() && t.Scalar() == "identity") {
    out = calibration::Constants::identity();
    return;
  }
  const yaml::Section tf = f.child("truth", {"C", "B", "A", "O_yx", "O_zy", "O_zx"});
  calibration::Constants c = out;  // keys not given keep the default truth's
  tf.read_vec3("C", c.C);
  tf.read_vec3("B", c.B);
  tf.read_vec3("A", c.A);
  tf.read("O_yx", c.O_yx);
  tf.read("O_zy", c.O_zy);
  tf.read("O_zx", c.O_zx);
  if ((c.B.array() <= 0.0).any() || (c.C.array() < 0.0).any()) {
    f.fail("truth", "must have B > 0 and C >= 0 on every axis (a monotonic sensor)");
  }
  out = c;
}

void read_mounting(const yaml::Section& f, Mat3& out) {
  if (!f.has("mounting_rotation_deg")) return;
  Vec3 deg = Vec3::Zero();
  f.read_vec3("mounting_rotation_deg", deg);
  if (!deg.allFinite() || (deg.array().abs() > 180.0).any())
    f.fail("mounting_rotation_deg", "must be three angles in degrees, each within +-180");
  const Vec3 rad = deg * (std::numbers::pi / 180.0);
  out = (Eigen::AngleAxisd(rad.z(), Vec3::UnitZ()) * Eigen::AngleAxisd(rad.y(), Vec3::UnitY()) *
         Eigen::AngleAxisd(rad.x(), Vec3::UnitX()))
            .toRotationMatrix();
}

}  // namespace helmcal::sim
