#pragma once
// The one physical world of the simulated lab: coils, ambient field, fixture and time.
// Everything the simulated instruments serve is derived from here, so the supply, the sensor and
// the reference always agree. Thread-safe: the Modbus server and the serial devices run on
// different threads. Its time is the injected Clock's: with a ManualClock, a test advances the
// coils' L/R settling instead of sleeping through it.
#include <chrono>
#include <mutex>
#include <optional>

#include "common/coil_geometry.hpp"
#include "common/lab_defaults.hpp"
#include "common/clock.hpp"
#include "hardware/sim/ambient_disturbance.hpp"
#include "hardware/orientation.hpp"
#include "hardware/units.hpp"

namespace helmcal::sim {

using hardware::Mat3;
using hardware::Orientation;
using hardware::Vec3;

struct WorldConfig {
  // True coil matrix K (uT/A): diagonal = coil constants, off-diagonal = cross-coupling.
  Mat3 coil_matrix_ut_per_a = Mat3::Identity() * kDefaultCoilConstantUtPerA;
  Vec3 earth_field_ut{20.0, 1.5, 43.5};        // ambient field in the coil frame
  double coil_time_constant_s = 0.005;         // L/R of the coils: current settles as 1 - e^(-t/tau)
  Orientation orientation = Orientation::initial;
  // The true shapes of the coil pairs: the field off the centre follows Biot-Savart
  // (calibration/coil_field). Without it the field is the centre field everywhere.
  std::optional<CoilGeometry> geometry;
  // How the ambient field moves from the world's start on (simulation.ambient); none by default.
  AmbientDisturbance ambient;
};

class World {
 public:
  explicit World(WorldConfig config, Clock& clock = real_clock());

  const WorldConfig& config() const { return config_; }
  // The world's time; the simulated instruments on this world keep theirs by it too.
  Clock& clock() const { return clock_; }

  // The current the supply drives now (A, signed, coil frame). The coil current follows it with
  // the L/R time constant.
  void set_drive_current(const Vec3& current_a);
  // The same, for a change that happened at `at` (the supply's slew, catching up on elapsed
  // ticks). A time before the last change counts as that change's time.
  void set_drive_current_at(const Vec3& current_a, Clock::SteadyTime at);
  Vec3 drive_current_a() const;
  // The coil current at this moment.
  Vec3 coil_current_a() const;
  // The ambient field's change d(t) now (uT, coil frame), uniform over the cage.
  Vec3 ambient_change_ut() const;
  // Seconds since the world started (the time simulation.ambient counts in).
  double elapsed_s() const;
  // E + d(t) + K I at the coil centre, coil frame (what the reference sees, before its own errors).
  Vec3 field_at_centre_ut() const;
  // The same field in the frame of the satellite's sensor: R^T (E + d(t) + K I).
  Vec3 field_in_sensor_frame_ut() const;
  // The field at a point of the fixture (metres from the coil centre, fixture frame, so it turns
  // with the fixture), in the fixture frame: R^T (E + d(t) + K(R p) I). The Earth field and its
  // change are uniform over the cage. Without a geometry, or at p = 0, exactly
  // field_in_sensor_frame_ut().
  Vec3 field_in_sensor_frame_at_ut(const Vec3& position_fixture_m) const;
  // The field at a point fixed in the cage (metres from the coil centre, coil frame: it does not
  // turn with the fixture), in the coil frame: E + d(t) + K(p) I. What a monitor there sees.
  Vec3 field_at_cage_point_ut(const Vec3& position_coil_m) const;

  void set_orientation(Orientation o);
  Orientation orientation() const;

  // Where the reference magnetometer stands (metres from the coil centre, coil frame): the
  // centre unless an operator moved it, e.g. to a monitoring place away from the test volume.
  void set_reference_position(const Vec3& position_coil_m);
  Vec3 reference_position_m() const;
  // What the reference sees before its own errors: field_at_cage_point_ut at its place.
  Vec3 field_at_reference_ut() const;

 private:
  Vec3 coil_current_locked(Clock::SteadyTime now) const;

  const WorldConfig config_;
  Clock& clock_;
  mutable std::mutex mutex_;
  Vec3 drive_a_ = Vec3::Zero();
  Vec3 current_at_change_a_ = Vec3::Zero();  // coil current when the drive last changed
  Clock::SteadyTime changed_at_;
  const Clock::SteadyTime started_at_;
  Orientation orientation_;
  Vec3 reference_position_m_ = Vec3::Zero();
};

}  // namespace helmcal::sim
