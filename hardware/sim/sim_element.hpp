#pragma once
// What every simulated magnetometer under calibration shares: the sensing element's physics (the
// field at its position, turned into its mounting, distorted by its true constants) and the
// `simulation.sensor(s)` keys that describe it.
#include <Eigen/Core>

#include "calibration/constants.hpp"
#include "common/yaml_reader.hpp"
#include "hardware/sim/world.hpp"

namespace helmcal::sim {

// The noise-free field (uT) the element reports, in its own axes:
// distort(truth, M^T f(p) / F) * F, f(p) the world's field at the fixture point p, M the mounting
// rotation (sensor -> fixture), F the field the truth is normalised at.
Vec3 sensed_field_ut(const World& world, const calibration::Constants& truth, const Mat3& mounting,
                     const Vec3& position_m, double truth_field_ut);

// `truth: paper_table1 | identity | {C, B, A, O_yx, O_zy, O_zx}` into `out` when present (a map's
// missing keys keep out's values).
void read_truth(const yaml::Section& f, calibration::Constants& out);
// `mounting_rotation_deg: [rx, ry, rz]` -> Rz(rz) Ry(ry) Rx(rx), into `out` when present.
void read_mounting(const yaml::Section& f, Mat3& out);

}  // namespace helmcal::sim
