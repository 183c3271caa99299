// The simulated reference magnetometer where the operator puts it: at the centre until it is
// moved (the control channel's reference_at), then the field at its new place, with that place's
// coil matrix and the same ambient change as everywhere in the cage.
#include <gtest/gtest.h>

#include <thread>

#include "calibration/coil_field.hpp"
#include "common/clock.hpp"
#include "common/error.hpp"
#include "hardware/assembly/lab.hpp"
#include "hardware/lab_config.hpp"
#include "hardware/sim/control_protocol.hpp"
#include "hardware/sim/sim_control_client.hpp"
#include "hardware/sim/simulated_lab.hpp"
#include "hardware/sim/world.hpp"

// A named namespace: the test files are built as one unity source.
namespace sim_reference_place_test {

using namespace helmcal;
using namespace std::chrono_literals;
using hardware::Mat3;
using hardware::Vec3;

const std::string kDrifting = std::string(HELMCAL_SOURCE_DIR) + "/config/simulated-drifting.yaml";

// A target that only knows where its reference is (the rest is never asked here).
class PlaceTarget : public sim::ControlTarget {
 public:
  void set_orientation(hardware::Orientation) override {}
  hardware::Orientation orientation() const override { return hardware::Orientation::initial; }
  sim::SimSupplyState supply_state() const override { return {}; }
  Vec3 field_at_centre_ut() const override { return Vec3::Zero(); }
  Vec3 field_in_sensor_frame_ut() const override { return Vec3::Zero(); }
  void set_modbus_faults(const sim::SimModbusFaults&) override {}
  sim::SimModbusFaults modbus_faults() const override { return {}; }
  void close_modbus_connections() override {}
  void trip_supply(int) override {}
  void set_serial_faults(sim::SerialDevice, const sim::SerialFaultState&) override {}
  sim::SerialFaultState serial_faults(sim::SerialDevice) const override { return {}; }
  void set_reference_position(const Vec3& p) override { place_m = p; }
  Vec3 reference_position_m() const override { return place_m; }
  Vec3 place_m = Vec3::Zero();
};

// The fixed target of the ControlTarget defaults: it cannot move its reference.
class FixedTarget : public PlaceTarget {
 public:
  void set_reference_position(const Vec3& p) override { sim::ControlTarget::set_reference_position(p); }
};

TEST(ReferencePlace, TheWorldsReferenceSeesThePlacesCoilMatrixAndTheSameAmbientChange) {
  ManualClock clock;
  sim::WorldConfig w;
  w.coil_time_constant_s = 0;
  w.geometry = CoilGeometry{};
  w.ambient.drift_ut_per_min = Vec3(0.06, 0.0, 0.08);
  sim::World world(w, clock);
  const Vec3 current_a(0.5, -0.3, 0.8);
  world.set_drive_current(current_a);
  clock.advance(30s);
  // Not moved: the centre.
  EXPECT_TRUE(world.reference_position_m().isZero(0.0));
  EXPECT_TRUE(world.field_at_reference_ut().isApprox(world.field_at_centre_ut(), 1e-12));
  const Vec3 place_m(0.22, 0.0, -0.18);
  world.set_reference_position(place_m);
  EXPECT_TRUE(world.reference_position_m().isApprox(place_m, 1e-15));
  const Mat3 k_p = calibration::coil_matrix_at(*w.geometry, w.coil_matrix_ut_per_a, place_m);
  const Vec3 expected = w.earth_field_ut + w.ambient.drift_ut_per_min * 0.5 + k_p * current_a;
  EXPECT_TRUE(world.field_at_reference_ut().isApprox(expected, 1e-9));
  // Far from what the centre sees: the place's own K, above any instrument's noise.
  EXPECT_GT((world.field_at_reference_ut() - world.field_at_centre_ut()).norm(), 0.5);
  // Back at the centre, the centre's field again.
  world.set_reference_position(Vec3::Zero());
  EXPECT_TRUE(world.field_at_reference_ut().isApprox(world.field_at_centre_ut(), 1e-12));
}

TEST(ReferencePlace, TheControlLineMovesTheReferenceAndRefusesBadPlaces) {
  PlaceTarget t;
  EXPECT_EQ(sim::handle_control_line(t, "reference_at?"), "ok reference_at_m=0,0,0");
  EXPECT_EQ(sim::handle_control_line(t, "reference_at 0.22,0,-0.18"), "ok reference_at_m=0.22,0,-0.18");
  EXPECT_TRUE(t.place_m.isApprox(Vec3(0.22, 0, -0.18), 1e-15));
  for (const char* bad : {"reference_at", "reference_at 0.2,0", "reference_at 0.2;0;0", "reference_at 0.2,0,0x",
                          "reference_at 0.2,0,0 1", "reference_at 11,0,0", "reference_at nan,0,0"}) {
    SCOPED_TRACE(bad);
    const std::string reply = sim::handle_control_line(t, bad);
    EXPECT_EQ(reply.rfind("error reference_at", 0), 0u) << reply;
  }
  // A refused place leaves the reference where it was.
  EXPECT_TRUE(t.place_m.isApprox(Vec3(0.22, 0, -0.18), 1e-15));
  FixedTarget fixed;
  EXPECT_EQ(sim::handle_control_line(fixed, "reference_at 0.2,0,0").rfind("error", 0), 0u);
  EXPECT_NE(sim::handle_control_line(t, "help").find("reference_at X,Y,Z"), std::string::npos);
}

TEST(ReferencePlace, TheOperatorMovesTheSimulatedReferenceAndItsDriverReadsThePlace) {
  const auto config = hardware::load_lab_config(kDrifting);
  ASSERT_TRUE(config.monitor.has_value());
  sim::SimulatedLab lab(config);
  lab.start();
  hardware::Lab drivers = hardware::make_lab(lab.lab_config());
  drivers.reference->open();
  sim::SimControlClient control(lab.endpoints().control);
  const auto mean_of = [&](int n) {
    drivers.reference->flush();
    Vec3 sum = Vec3::Zero();
    for (int i = 0; i < n; ++i) sum += drivers.reference->read(2000ms).field_ut;
    return Vec3(sum / n);
  };
  const Vec3 current_a(0.5, -0.4, 0.6);
  lab.world().set_drive_current(current_a);
  std::this_thread::sleep_for(100ms);
  const Vec3 at_centre = mean_of(5);
  const Vec3 place_m = config.monitor->position_m;
  control.set_reference_position(place_m);
  EXPECT_TRUE(control.reference_position_m().isApprox(place_m, 1e-12));
  const Vec3 at_place = mean_of(5);
  // What moved is the coils' field only (the ambient ramp is below 1 nT over the test): K(p) I
  // instead of K I.
  const auto& wc = lab.world().config();
  const Mat3 k_p = calibration::coil_matrix_at(*wc.geometry, wc.coil_matrix_ut_per_a, place_m);
  const Vec3 expected = (k_p - wc.coil_matrix_ut_per_a) * current_a;
  EXPECT_GT(expected.norm(), 0.5);
  EXPECT_LT((at_place - at_centre - expected).norm(), 0.02)
      << (at_place - at_centre).transpose() << " vs " << expected.transpose();
  control.set_reference_position(Vec3::Zero());
  EXPECT_LT((mean_of(5) - at_centre).norm(), 0.02);
  lab.world().set_drive_current(Vec3::Zero());
  drivers.reference->close();
  lab.stop();
}

}  // namespace sim_reference_place_test
