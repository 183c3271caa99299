// `ambient: cancel` in a playback on the simulated lab with a known ambient step (tests/integration/
// sim-fast-ambient.yaml: 0.45 uT for 1 s of every 2 s from 3 s on): the reference at the centre
// tracks the profile within the bound docs/ambient.md states for the orbit (0.05 uT rms), while
// with `ambient: off` the step is in the tracking.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iostream>

#include "runfolder/playback_rows_file.hpp"
#include "tests/integration/sim_campaign.hpp"
#include "tests/support/temp_dir.hpp"

namespace helmcal::sequencer {
namespace ambient_playback_test {

using test::SimCampaign;

const std::string kLab = std::string(HELMCAL_SOURCE_DIR) + "/tests/integration/sim-fast-ambient.yaml";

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
  SimCampaign lab(kLab);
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

TEST(AmbientPlayback, WithCancelTheReferenceTracksTheProfileWithinTheBoundAndWithoutTheStepIsInIt) {
  const Tracking cancel = play("cancel");
  ASSERT_EQ(cancel.summary.outcome, RunState::done) << cancel.summary.reason;
  ASSERT_EQ(cancel.updates, 81);
  EXPECT_LT(cancel.rms_ut, 0.05);
  const Tracking off = play("off");
  ASSERT_EQ(off.summary.outcome, RunState::done) << off.summary.reason;
  ASSERT_EQ(off.updates, 81);
  // The step is on half the time: its 0.45 uT alone gives about 0.32 uT rms.
  EXPECT_GT(off.rms_ut, 0.2);
  std::cout << "playback tracking rms (reference - target) over " << cancel.updates << " updates: cancel "
            << cancel.rms_ut << " uT, off " << off.rms_ut << " uT\n";
}

}  // namespace ambient_playback_test
}  // namespace helmcal::sequencer
