#include "hardware/sim/world.hpp"

#include <algorithm>
#include <cmath>

#include "calibration/coil_field.hpp"

namespace helmcal::sim {

World::World(WorldConfig config, Clock& clock)
    : config_(std::move(config)), clock_(clock), changed_at_(clock.now()), started_at_(changed_at_), orientation_(config_.orientation) {}

Vec3 World::coil_current_locked(Clock::SteadyTime now) const {
  const double tau = config_.coil_time_constant_s;
  if (tau <= 0.0) return drive_a_;
  const double t = std::chrono::duration<double>(now - changed_at_).count();
  const double remaining = std::exp(-t / tau);
  return drive_a_ + (current_at_change_a_ - drive_a_) * remaining;
}

void World::set_drive_current(const Vec3& current_a) { set_drive_current_at(current_a, clock_.now()); }

void World::set_drive_current_at(const Vec3& current_a, Clock::SteadyTime at) {
  std::lock_guard lock(mutex_);
  at = std::max(at, changed_at_);
  current_at_change_a_ = coil_current_locked(at);
  drive_a_ = current_a;
  changed_at_ = at;
}

Vec3 World::drive_current_a() const {
  std::lock_guard lock(mutex_);
  return drive_a_;
}

Vec3 World::coil_current_a() const {
  std::lock_guard lock(mutex_);
  return coil_current_locked(clock_.now());
}

double World::elapsed_s() const { return std::chrono::duration<double>(clock_.now() - started_at_).count(); }

Vec3 World::ambient_change_ut() const {
  if (config_.ambient.none()) return Vec3::Zero();
  return sim::ambient_change_ut(config_.ambient, elapsed_s());
}

Vec3 World::field_at_centre_ut() const {
  return config_.earth_field_ut + ambient_change_ut() + config_.coil_matrix_ut_per_a * coil_current_a();
}

Vec3 World::field_in_sensor_frame_ut() const {
  const Vec3 b = field_at_centre_ut();
  // R is diagonal with entries +-1, so R^T = R.
  return hardware::rotation(orientation()).transpose() * b;
}

Vec3 World::field_in_sensor_frame_at_ut(const Vec3& position_fixture_m) const {
  if (!config_.geometry || position_fixture_m.isZero(0.0)) return field_in_sensor_frame_ut();
  const Mat3 r = hardware::rotation(orientation());
  const Mat3 k = calibration::coil_matrix_at(*config_.geometry, config_.coil_matrix_ut_per_a, r * position_fixture_m);
  return r.transpose() * (config_.earth_field_ut + ambient_change_ut() + k * coil_current_a());
}

Vec3 World::field_at_cage_point_ut(const Vec3& position_coil_m) const {
  if (!config_.geometry || position_coil_m.isZero(0.0)) return field_at_centre_ut();
  const Mat3 k = calibration::coil_matrix_at(*config_.geometry, config_.coil_matrix_ut_per_a, position_coil_m);
  return config_.earth_field_ut + ambient_change_ut() + k * coil_current_a();
}

void World::set_orientation(Orientation o) {
  std::lock_guard lock(mutex_);
  orientation_ = o;
}

Orientation World::orientation() const {
  std::lock_guard lock(mutex_);
  return orientation_;
}

void World::set_reference_position(const Vec3& position_coil_m) {
  std::lock_guard lock(mutex_);
  reference_position_m_ = position_coil_m;
}

Vec3 World::reference_position_m() const {
  std::lock_guard lock(mutex_);
  return reference_position_m_;
}

Vec3 World::field_at_reference_ut() const { return field_at_cage_point_ut(reference_position_m()); }

}  // namespace helmcal::sim
