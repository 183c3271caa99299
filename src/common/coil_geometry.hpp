#pragma once
// The shape of a Helmholtz cage's three coil pairs: enough to compute, by Biot-Savart, how the
// field departs from its centre value at a sensor away from the centre (calibration/coil_field).
// Plain data: the lab config's `coils.geometry:` fills it (docs/lab-config.md).
#include <array>

namespace helmcal {

enum class CoilShape {
  square,  // four straight sides; size_m is the side length
  round,   // a circle; size_m is the diameter
};

struct CoilAxisGeometry {
  CoilShape shape = CoilShape::square;
  double size_m = 1.0;      // square side or round diameter, measured on the winding's centre line
  double spacing_m = 0.5445;  // between the planes of the pair's two coils (square Helmholtz: 0.5445 side)
};

struct CoilGeometry {
  std::array<CoilAxisGeometry, 3> axes;  // the pairs that make the field along x, y, z (coil frame)
};

}  // namespace helmcal
