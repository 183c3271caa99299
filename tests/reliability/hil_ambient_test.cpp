// `helmcal hil --ambient cancel|off` on the drifting simulated lab (config/simulated-drifting.yaml,
// its lift's step of 0.45 uT made to come for 2 s of every 4 s so that a test sees it a few times),
// served by `helmcal simulate`, a client setting a slowly moving field at 10 per second:
// - with cancel, the true field at the centre (the simulator's, `field?`) less the field asked is
//   the same inside the steps as outside them, within the noise; with off it is the step apart;
// - hil.csv carries the d each set was decided with, and under cancel the currents set are
//   K^-1 (b - E_hat - d) with that d (under off, without it).
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <thread>

#include "runfolder/cage_file.hpp"
#include "runfolder/hil_rows_file.hpp"
#include "tests/reliability/hil_rig.hpp"

namespace hil_ambient_test {

using namespace helmcal;
using namespace helmcal::reliability;
using namespace std::chrono_literals;
using helmcal::hardware::Vec3;

// The lift of config/simulated-drifting.yaml, made faster; the first step comes once the
// Earth-field estimate is likely done (a step's edge inside it biases E_hat and E_m alike, which
// the comparison below does not see, but it is not what the test is about).
constexpr double kStepAtS = 20.0, kStepForS = 2.0, kStepEveryS = 4.0;
constexpr double kStepUt = 0.45;

class HilAmbient : public HilProcess {
 protected:
  YAML::Node sim_config() override {
    YAML::Node doc = fast_sim_config("simulated-drifting.yaml", "simulated-supply.yaml");
    YAML::Node step = doc["simulation"]["ambient"]["steps"][0];
    step["at_s"] = kStepAtS;
    step["for_s"] = kStepForS;
    step["every_s"] = kStepEveryS;
    return doc;
  }

  // The world's time to the nearest edge of a step, and whether the step is on.
  static std::pair<double, bool> step_phase(double t_s) {
    if (t_s < kStepAtS) return {kStepAtS - t_s, false};
    const double phase = std::fmod(t_s - kStepAtS, kStepEveryS);
    return {std::min({phase, std::abs(phase - kStepForS), kStepEveryS - phase}), phase < kStepForS};
  }

  struct Session {
    std::vector<Vec3> inside, outside;  // the true field less the field asked, by the step's state
  };

  // A client setting a field that turns slowly, at 10 per second, until the world has seen two
  // steps; after each set, the simulator's true field at the centre and its clock.
  Session run_session(const std::string& mode) {
    Session out;
    start_hil({"--ambient", mode, "--clients", "1"});
    if (::testing::Test::HasFatalFailure()) return out;
    auto c = client("ambient-" + mode, 10.0);
    const double until_s = std::max(control->ambient().first, kStepAtS) + 2 * kStepEveryS;
    for (int k = 0;; ++k) {
      const auto period_start = std::chrono::steady_clock::now();
      const double angle = 0.05 * k;
      const Vec3 field_ut(15.0 + 2.0 * std::cos(angle), -5.0 + 2.0 * std::sin(angle), 25.0);
      c->send({{"type", "set"}, {"id", "s" + std::to_string(k)}, {"t_s", 0.1 * k},
               {"field_ut", {field_ut(0), field_ut(1), field_ut(2)}}});
      const auto applied = c->reply_of("applied");
      EXPECT_TRUE(applied.has_value()) << "set " << k << " was not applied";
      if (!applied) break;
      std::this_thread::sleep_for(50ms);  // ten L/R of the simulated coils
      const auto [t_s, d_ut] = control->ambient();
      const Vec3 truth_ut = control->field_ut().first;
      // Sets held across an edge (or just after one) are left out: they may fall either side.
      const auto [to_edge_s, on] = step_phase(t_s);
      if (k > 0 && to_edge_s > 0.2) (on ? out.inside : out.outside).push_back(truth_ut - field_ut);
      if (t_s > until_s) break;
      std::this_thread::sleep_until(period_start + 100ms);
    }
    c->close();
    EXPECT_EQ(hil->wait(30s).code, 0) << hil->output();
    return out;
  }

  static Vec3 mean(const std::vector<Vec3>& v) {
    Vec3 sum = Vec3::Zero();
    for (const Vec3& x : v) sum += x;
    return sum / static_cast<double>(v.size());
  }

  // hil.csv's applied rows: the d recorded (its norm, those inside and outside a step seen by
  // their size), and the largest |K set_a + E_hat + d_cancelled - b| with d_cancelled the row's d
  // (cancel) or zero (off): the currents are those of the d recorded.
  struct Recorded {
    int near_zero = 0, near_step = 0;
    double worst_residual_ut = 0.0;
    bool with_ambient = true;
  };
  Recorded recorded(bool cancelled) {
    Recorded r;
    const runfolder::CageFile cage = runfolder::read_cage_file((run_dir / "cage.json").string());
    for (const runfolder::HilRow& row : runfolder::read_hil_rows((run_dir / "hil.csv").string()).rows) {
      if (row.result != runfolder::HilRowsFile::kApplied) continue;
      if (!row.ambient_ut) {
        r.with_ambient = false;
        continue;
      }
      if (!row.ambient_ut->allFinite()) continue;  // before the monitor's first usable sample
      const double d_ut = row.ambient_ut->norm();
      if (d_ut < 0.1) ++r.near_zero;
      if (std::abs(d_ut - kStepUt) < 0.07) ++r.near_step;
      const Vec3 taken_out_ut = cancelled ? *row.ambient_ut : Vec3::Zero();
      const Vec3 residual = cage.matrix_used_ut_per_a * row.set_a + cage.earth_field_ut + taken_out_ut - row.field_ut;
      r.worst_residual_ut = std::max(r.worst_residual_ut, residual.norm());
    }
    return r;
  }
};

TEST_F(HilAmbient, WithCancelTheFieldAtTheCentreIsTheFieldAskedInsideTheStepsAsOutside) {
  const Session s = run_session("cancel");
  ASSERT_FALSE(HasFatalFailure());
  ASSERT_GE(s.inside.size(), 10u);
  ASSERT_GE(s.outside.size(), 10u);
  // Outside the steps the error is the cage's own (E_hat and K as estimated, the reference's
  // offset); inside, with the step cancelled, the same within the noise.
  const Vec3 quiet = mean(s.outside);
  double worst_ut = 0.0;
  for (const Vec3& e : s.inside) worst_ut = std::max(worst_ut, (e - quiet).norm());
  const double moved_ut = (mean(s.inside) - quiet).norm();
  EXPECT_LT(moved_ut, 0.03);
  EXPECT_LT(worst_ut, 0.06);
  const Recorded r = recorded(true);
  EXPECT_TRUE(r.with_ambient) << "hil.csv has no ambient columns";
  EXPECT_GE(r.near_zero, 10);
  EXPECT_GE(r.near_step, 10) << "the d recorded does not show the step";
  EXPECT_LT(r.worst_residual_ut, 1e-3) << "the currents set are not K^-1 (b - E_hat - d) with the d recorded";
  std::cout << "hil, ambient: cancel: inside the steps, the true field less the field asked moved " << moved_ut
            << " uT from outside (worst set " << worst_ut << " uT, " << s.inside.size() << " sets inside, "
            << s.outside.size() << " outside)\n";
}

TEST_F(HilAmbient, WithoutCancelTheFieldAtTheCentreIsTheStepAwayInsideTheSteps) {
  const Session s = run_session("off");
  ASSERT_FALSE(HasFatalFailure());
  ASSERT_GE(s.inside.size(), 10u);
  ASSERT_GE(s.outside.size(), 10u);
  const double moved_ut = (mean(s.inside) - mean(s.outside)).norm();
  EXPECT_NEAR(moved_ut, kStepUt, 0.05);
  const Recorded r = recorded(false);
  EXPECT_TRUE(r.with_ambient) << "hil.csv has no ambient columns";
  EXPECT_GE(r.near_step, 10) << "the d recorded does not show the step";
  EXPECT_LT(r.worst_residual_ut, 1e-3) << "off moved the currents";
  std::cout << "hil, ambient: off: inside the steps, the true field less the field asked moved " << moved_ut
            << " uT from outside (" << s.inside.size() << " sets inside, " << s.outside.size() << " outside)\n";
}

}  // namespace hil_ambient_test
