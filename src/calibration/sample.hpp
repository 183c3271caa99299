#pragma once
// Input rows of a calibration: what the sensor read, and what we know about the field applied.
#include <Eigen/Core>
#include <optional>

#include "calibration/constants.hpp"

namespace helmcal::calibration {

// One sensor reading (uT, sensor frame). Rows sharing `point` (>= 0) are repeated samples of one
// applied field and are averaged, as the paper's 4 samples; point < 0 means "a point of its own".
struct Sample {
  Vec3 reading_ut = Vec3::Zero();
  long point = -1;
  std::optional<Vec3> applied_ut;  // applied field in the sensor frame, uT, when known
  bool overflow = false;           // the sensor flagged saturation (HMC5883L -4096)
};

// One un-averaged reading of a multi-orientation campaign, for the joint fit: `applied_ut` is the
// target b in the sensor frame and `rotation` the fixture orientation R (sensor -> coil, a
// diagonal +-1 matrix for the paper's turns). The sensor saw b + R e, e the residual field.
struct OrientedSample {
  Vec3 reading_ut = Vec3::Zero();
  Vec3 applied_ut = Vec3::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  long point = -1;
};

}  // namespace helmcal::calibration
