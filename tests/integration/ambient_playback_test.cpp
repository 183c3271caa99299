// `ambient: cancel` in a playback on the drifting simulated lab (config/simulated-drifting.yaml, its
// lift's 0.45 uT step made to come for about 1 s of every 2 s from 3 s on, so that an 8 s playback
// sees four): the reference at the centre tracks the profile within the bound docs/ambient.md holds
// the orbit's playback to (0.05 uT rms), while with `ambient: off` the step is in the tracking. The
// shipped lab, not sim-fast-ambient.yaml: its supply.readback_settle_ms (25 ms) lets the coils
// settle before an update's readings, as the orbit's figure had them; without it the monitor's d
// is read while the coils still move and carries that into the next update (0.063 uT rms measured
// so at 10 updates per second).
// The step's period (2.025 s) and length (1.0125 s) put its edges at phases 12.5 ms
// apart across the 100 ms between updates. With a period of exactly 2 s every edge fell at the same
// phase, one that depended on how long the Earth-field estimate took: a monitor sample that did not
// bracket the readings then missed all of them or none (0.143 uT rms or 0.02 from run to run); so
// spread, that code measured 0.089 uT every time, and the bracketing one 0.019.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include <yaml-cpp/yaml.h>

#include "runfolder/playback_rows_file.hpp"
#include "tests/integration/sim_campaign.hpp"
#include "tests/support/temp_dir.hpp"

namespace helmcal::sequencer {
namespace ambient_playback_test {

using test::SimCampaign;

// config/simulated-drifting.yaml with its step faster and out of step with the updates, written into `dir`.
std::string drifting_lab(const std::string& dir) {
  const std::string source = std::string(HELMCAL_SOURCE_DIR) + "/config/";
  YAML::Node doc = YAML::LoadFile(source + "simulated-drifting.yaml");
  doc["supply"]["register_map"] = source + doc["supply"]["register_map"].as<std::string>();
  YAML::Node step = doc["simulation"]["ambient"]["steps"][0];
  step["at_s"] = 3.0;
  step["for_s"] = 1.0125;
  step["every_s"] = 2.025;
  YAML::Emitter out;
  out << doc;
  const std::string path = dir + "/drifting-fast.yaml";
  std::ofstream(path) << out.c_str() << "\n";
  return path;
}

// A field turning slowly about (15, -5, 25) uT, 10 updates per second for 8 s: four of the steps.
void write_profile(const std::string& path) {
  std::ofstream out(path);
  out << "# a slowly turning field\nt_s,bx_ut,by_ut,bz_ut\n";
  for (int k = 0; k <= 80; ++k) {
    const double a = 0.05 * k;
    out << 0.1 * k << "," << 15 + 2 * std::cos(a) << "," << -5 + 2 * std::sin(a) << ",25\n";
  }
}

// The tracking rms (reference - target) over the updates, from playback.csv.
struct Tracking {
  RunSummary summary;
  double rms_ut = 0.0;
  long updates = 0;
};

Tracking play(const std::string& mode) {
  const helmcal::test_support::TempDir scratch("ambient-playback-" + mode);
  const std::string dir = scratch.path().string();
  const std::string profile = dir + "/profile.csv";
  write_profile(profile);
  SimCampaign lab(drifting_lab(dir));
  Interrupts irq;
  Tracking out;
  out.summary = lab.run(parse_procedure("metadata: {name: it-ambient-playback-" + mode + "}\nambient: " + mode +
                                            "\nsteps:\n  - earth_field: {current_a: 0.5, samples: 8, settle_s: 0.03}\n"
                                            "  - playback: {profile: \"" + profile + "\", ambient_samples: 4}\n",
                                        mode + ".yaml"),
                        dir, false, irq);
  if (out.summary.outcome != RunState::done) return out;
  double sum_sq = 0.0;
  for (const runfolder::PlaybackRow& r : runfolder::read_playback_rows(dir + "/playback.csv").rows) {
    sum_sq += (r.reference_ut - r.target_ut).squaredNorm();
    ++out.updates;
  }
  out.rms_ut = out.updates > 0 ? std::sqrt(sum_sq / static_cast<double>(out.updates)) : 0.0;
  return out;
}

TEST(AmbientPlayback, WithCancelTheStepIsTakenOutOfTheTrackingAndWithoutItIsInIt) {
  const Tracking cancel = play("cancel");
  ASSERT_EQ(cancel.summary.outcome, RunState::done) << cancel.summary.reason;
  ASSERT_EQ(cancel.updates, 81);
  const Tracking off = play("off");
  ASSERT_EQ(off.summary.outcome, RunState::done) << off.summary.reason;
  ASSERT_EQ(off.updates, 81);
  // The step is on half the time: its 0.45 uT alone gives about 0.32 uT rms.
  EXPECT_GT(off.rms_ut, 0.2);
  EXPECT_LT(cancel.rms_ut, 0.05) << "off: " << off.rms_ut << " uT rms";
}

}  // namespace ambient_playback_test
}  // namespace helmcal::sequencer
