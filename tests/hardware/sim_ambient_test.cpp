// The simulated lab's moving ambient field (simulation.ambient) and its monitor magnetometer
// (simulation.monitor, the lab's monitor: section): the change comes at the configured times and
// sizes, is the same at every point of the cage, and the monitor at its own place sees it beside
// its own coil matrix K_m, through the reference's driver.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <thread>

#include "calibration/coil_field.hpp"
#include "common/clock.hpp"
#include "common/error.hpp"
#include "hardware/assembly/lab.hpp"
#include "hardware/lab_config.hpp"
#include "hardware/sim/ambient_disturbance.hpp"
#include "hardware/sim/sim_monitor.hpp"
#include "hardware/sim/simulated_lab.hpp"
#include "hardware/sim/world.hpp"

// A named namespace: the test files are built as one unity source.
namespace sim_ambient_test {

using namespace helmcal;
using namespace std::chrono_literals;
using hardware::Mat3;
using hardware::Vec3;

const std::string kDrifting = std::string(HELMCAL_SOURCE_DIR) + "/config/simulated-drifting.yaml";

sim::AmbientDisturbance lift() {
  sim::AmbientDisturbance d;
  d.drift_ut_per_min = Vec3(0.06, 0.0, 0.08);
  d.steps.push_back({60.0, 30.0, Vec3(0.0, 0.27, 0.36), 90.0});
  return d;
}

std::string ambient_error_of(const std::string& text) {
  try {
    sim::parse_ambient_disturbance(YAML::Load(text), "lab.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

std::string lab_error_of(const std::string& from, const std::string& to) {
  std::ifstream in(kDrifting);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto at = text.find(from);
  if (at == std::string::npos) return "the test's text '" + from + "' is not in the config";
  text.replace(at, from.size(), to);
  try {
    // Read as if it were the shipped file, so its preset is found.
    const auto c = hardware::parse_lab_config(YAML::Load(text), kDrifting);
    sim::check_simulated_lab(c);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(AmbientDisturbance, RampAndStepsComeAtTheirTimesAndSizes) {
  const sim::AmbientDisturbance d = lift();
  EXPECT_TRUE(sim::ambient_change_ut(d, 0.0).isZero(1e-12));
  EXPECT_TRUE(sim::ambient_change_ut(d, -5.0).isZero(1e-12));
  // 30 s in: half a minute of ramp, no step yet.
  EXPECT_TRUE(sim::ambient_change_ut(d, 30.0).isApprox(Vec3(0.03, 0.0, 0.04), 1e-12));
  const Vec3 step(0.0, 0.27, 0.36);
  EXPECT_NEAR(step.norm(), 0.45, 1e-12);
  // On from 60 s to just before 90 s, then back every 90 s.
  for (const double t : {60.0, 75.0, 89.99, 150.0, 179.9, 240.0}) {
    SCOPED_TRACE(t);
    EXPECT_TRUE(sim::ambient_change_ut(d, t).isApprox(d.drift_ut_per_min * t / 60.0 + step, 1e-12));
  }
  for (const double t : {59.99, 90.0, 120.0, 149.99, 180.0}) {
    SCOPED_TRACE(t);
    EXPECT_TRUE(sim::ambient_change_ut(d, t).isApprox(d.drift_ut_per_min * t / 60.0, 1e-12));
  }
}

TEST(AmbientDisturbance, NoiseIsTheRoomsHeldForItsPeriodWithItsSigma) {
  sim::AmbientDisturbance d;
  d.noise_ut = 0.02;
  // The same moment gives the same value to whoever asks; within one period too.
  EXPECT_TRUE(sim::ambient_change_ut(d, 12.31).isApprox(sim::ambient_change_ut(d, 12.31)));
  EXPECT_TRUE(sim::ambient_change_ut(d, 12.30).isApprox(sim::ambient_change_ut(d, 12.39)));
  EXPECT_FALSE(sim::ambient_change_ut(d, 12.35).isApprox(sim::ambient_change_ut(d, 12.45)));
  const int n = 20000;
  Vec3 sum = Vec3::Zero();
  Vec3 sum_sq = Vec3::Zero();
  for (int i = 0; i < n; ++i) {
    const Vec3 v = sim::ambient_change_ut(d, (i + 0.5) * sim::kAmbientNoisePeriodS);
    sum += v;
    sum_sq += v.cwiseProduct(v);
  }
  for (int axis = 0; axis < 3; ++axis) {
    const double mean = sum[axis] / n;
    const double sigma = std::sqrt(sum_sq[axis] / n - mean * mean);
    EXPECT_NEAR(mean, 0.0, 5 * d.noise_ut / std::sqrt(n));
    EXPECT_NEAR(sigma, d.noise_ut, 0.03 * d.noise_ut);
  }
}

TEST(AmbientDisturbance, SectionReadAndMistakesLocated) {
  const auto d = sim::parse_ambient_disturbance(YAML::Load(R"(
drift_ut_per_min: [0.1, 0, 0]
steps:
  - {at_s: 10, for_s: 5, ut: [0, 0.5, 0]}
  - {at_s: 60, for_s: 30, every_s: 90, ut: [0, 0.27, 0.36]}
noise_ut: 0.003
)"),
                                                "lab.yaml");
  EXPECT_DOUBLE_EQ(d.drift_ut_per_min.x(), 0.1);
  ASSERT_EQ(d.steps.size(), 2u);
  EXPECT_DOUBLE_EQ(d.steps[0].every_s, 0.0);
  EXPECT_DOUBLE_EQ(d.steps[1].every_s, 90.0);
  EXPECT_DOUBLE_EQ(d.steps[1].ut.z(), 0.36);
  EXPECT_DOUBLE_EQ(d.noise_ut, 0.003);
  EXPECT_TRUE(sim::parse_ambient_disturbance(YAML::Node(), "lab.yaml").none());
  EXPECT_NE(ambient_error_of("drift_ut_per_minute: [1, 0, 0]\n").find("lab.yaml:1:1: unknown key 'drift_ut_per_minute'"),
            std::string::npos);
  EXPECT_NE(ambient_error_of("steps:\n  - {at_s: 10, for_s: 5}\n").find("simulation.ambient.steps[0].ut is missing"),
            std::string::npos);
  EXPECT_NE(ambient_error_of("steps:\n  - {at_s: 0, for_s: 90, every_s: 90, ut: [0, 0, 1]}\n").find("shorter than every_s"),
            std::string::npos);
  EXPECT_NE(ambient_error_of("steps: {at_s: 0}\n").find("must be a list"), std::string::npos);
  EXPECT_NE(ambient_error_of("noise_ut: -1\n").find("lab.yaml:1:11"), std::string::npos);
}

TEST(AmbientWorld, TheChangeIsUniformOverTheCageAndComesOnTime) {
  ManualClock clock;
  sim::WorldConfig w;
  w.coil_time_constant_s = 0;
  w.geometry = CoilGeometry{};
  w.ambient = lift();
  sim::World world(w, clock);
  const Vec3 monitor_m(0.22, 0.0, -0.18);
  world.set_drive_current(Vec3(0.5, -0.3, 0.8));
  const Mat3 k_m = calibration::coil_matrix_at(*w.geometry, w.coil_matrix_ut_per_a, monitor_m);
  const Vec3 coils_at_monitor = k_m * world.coil_current_a();
  const Vec3 coils_at_centre = w.coil_matrix_ut_per_a * world.coil_current_a();
  // The monitor's place has its own K: a difference far above any instrument's noise.
  EXPECT_GT((coils_at_monitor - coils_at_centre).norm(), 0.5);
  clock.advance(59s);
  const Vec3 before = world.field_at_cage_point_ut(monitor_m) - coils_at_monitor - w.earth_field_ut;
  clock.advance(2s);
  const Vec3 during = world.field_at_cage_point_ut(monitor_m) - coils_at_monitor - w.earth_field_ut;
  EXPECT_NEAR(world.elapsed_s(), 61.0, 1e-9);
  EXPECT_TRUE(before.isApprox(w.ambient.drift_ut_per_min * 59.0 / 60.0, 1e-9));
  EXPECT_TRUE((during - before).isApprox(Vec3(0.0, 0.27, 0.36) + w.ambient.drift_ut_per_min * 2.0 / 60.0, 1e-9));
  // The same change at the centre and in the sensor's frame, whichever the orientation.
  EXPECT_TRUE((world.field_at_centre_ut() - coils_at_centre - w.earth_field_ut).isApprox(during, 1e-9));
  world.set_orientation(hardware::Orientation::z180);
  const Mat3 r = hardware::rotation(hardware::Orientation::z180);
  EXPECT_TRUE(world.field_in_sensor_frame_ut().isApprox(r.transpose() * world.field_at_centre_ut(), 1e-12));
  // The monitor stands in the cage: turning the fixture does not move it.
  EXPECT_TRUE((world.field_at_cage_point_ut(monitor_m) - coils_at_monitor - w.earth_field_ut).isApprox(during, 1e-9));
}

TEST(SimMonitor, ItsResponseStaysWithinTheDataSheetsBoundsAndSaturatesAtItsRange) {
  const sim::SimMonitorConfig c;
  const Mat3 s = sim::monitor_response(c);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(s(i, i), 1.0, 0.005);
  EXPECT_LT(s.cwiseAbs().maxCoeff() - s.diagonal().cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((s - Mat3(s.diagonal().asDiagonal())).cwiseAbs().maxCoeff(), std::sin(0.5 * M_PI / 180));
  sim::WorldConfig w;
  w.earth_field_ut = Vec3(150, -150, 20);
  sim::World world(w);
  const Vec3 b = sim::monitor_reading_ut(world, c);
  EXPECT_DOUBLE_EQ(b.x(), c.range_ut);
  EXPECT_DOUBLE_EQ(b.y(), -c.range_ut);
  EXPECT_LT(std::abs(b.z()), c.range_ut);
}

TEST(SimMonitor, TheDriftingLabHasAMonitorAwayFromTheCentre) {
  const auto c = hardware::load_lab_config(kDrifting);
  ASSERT_TRUE(c.monitor.has_value());
  EXPECT_EQ(c.monitor->line.tag, "F");
  EXPECT_EQ(c.monitor->line.section, "monitor");
  EXPECT_GT(c.monitor->position_m.norm(), 0.2);
  ASSERT_TRUE(c.coils.geometry.has_value());
  EXPECT_NO_THROW(sim::check_simulated_lab(c));
}

TEST(SimMonitor, BadMonitorSectionsAreRefusedWithTheirPlace) {
  const std::string place = "  position_m: [0.22, 0.0, -0.18]\n";
  EXPECT_NE(lab_error_of(place, "  place_m: [0.22, 0.0, -0.18]\n").find("unknown key 'place_m' in monitor"),
            std::string::npos);
  const std::string missing = lab_error_of(place, "");
  EXPECT_NE(missing.find("monitor.position_m is missing"), std::string::npos) << missing;
  EXPECT_EQ(missing.rfind(kDrifting + ":", 0), 0u) << missing;
  EXPECT_NE(lab_error_of(place, "  position_m: [0.0, 0.0, 0.01]\n").find("at the coil centre"), std::string::npos);
  EXPECT_NE(lab_error_of("\nmonitor:\n", "\nmonitor_old:\n").find("unknown key 'monitor_old'"), std::string::npos);
}

TEST(SimMonitor, ASimulatedMonitorWithoutTheLabsIsRefused) {
  std::ifstream in(kDrifting);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  YAML::Node doc = YAML::Load(text);
  doc.remove("monitor");
  std::string e = "no error";
  try {
    sim::check_simulated_lab(hardware::parse_lab_config(doc, kDrifting));
  } catch (const InputError& error) {
    e = error.what();
  }
  EXPECT_NE(e.find("simulation.monitor describes a monitor the lab does not have"), std::string::npos) << e;
}

TEST(SimMonitor, TheDriverReadsWhatTheMonitorSeesAtItsPlace) {
  const auto config = hardware::load_lab_config(kDrifting);
  sim::SimulatedLab lab(config);
  lab.start();
  ASSERT_TRUE(lab.has_monitor());
  EXPECT_FALSE(lab.endpoints().monitor.empty());
  const hardware::LabConfig running = lab.lab_config();
  hardware::Lab drivers = hardware::make_lab(running);
  ASSERT_TRUE(drivers.monitor);
  EXPECT_NE(drivers.monitor->open().find("FLUXGATE"), std::string::npos);
  const sim::SimMonitorConfig& mc = lab.monitor_config();
  ASSERT_TRUE(mc.position_m.has_value());
  EXPECT_TRUE(mc.position_m->isApprox(config.monitor->position_m));
  const auto mean_of = [&](int n) {
    Vec3 sum = Vec3::Zero();
    for (int i = 0; i < n; ++i) sum += drivers.monitor->read(2000ms).field_ut;
    return Vec3(sum / n);
  };
  // The coils off, the ramp below 1 nT over this test: the reading is S E + offset.
  drivers.monitor->flush();
  const Vec3 off = mean_of(5);
  EXPECT_LT((off - sim::monitor_reading_ut(lab.world(), mc)).norm(), 0.01);
  // A current the world drives: the monitor sees K_m I, not the centre's K I.
  const Vec3 current_a(0.5, -0.4, 0.6);
  lab.world().set_drive_current(current_a);
  std::this_thread::sleep_for(100ms);
  drivers.monitor->flush();
  const Vec3 on = mean_of(5);
  const Mat3 k_m = calibration::coil_matrix_at(*lab.world().config().geometry, lab.world().config().coil_matrix_ut_per_a,
                                               *mc.position_m);
  const Vec3 expected = sim::monitor_response(mc) * k_m * current_a;
  EXPECT_LT((on - off - expected).norm(), 0.01) << (on - off).transpose() << " vs " << expected.transpose();
  EXPECT_GT((on - off - sim::monitor_response(mc) * lab.world().config().coil_matrix_ut_per_a * current_a).norm(), 0.5);
  lab.world().set_drive_current(Vec3::Zero());
  drivers.monitor->close();
  lab.stop();
}

}  // namespace sim_ambient_test

namespace sim_ambient_test {

TEST(SimMonitor, AMonitorSectionThatCannotReadTheSimulatedFluxgateIsRefused) {
  const std::string e = lab_error_of("tag: F", "tag: R");
  EXPECT_NE(e.find("monitor cannot read the simulated monitor"), std::string::npos) << e;
  EXPECT_EQ(e.rfind(kDrifting + ":", 0), 0u) << e;
}

}  // namespace sim_ambient_test
