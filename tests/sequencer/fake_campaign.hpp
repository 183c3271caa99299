#pragma once
// A whole four-orientation campaign against the in-test fake lab, in a scratch run folder: the
// engine tests and the run-folder tests drive the same one.
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>

#include "common/clock.hpp"
#include "sequencer/engine.hpp"
#include "sequencer/fake_lab.hpp"
#include "runfolder/measurements_file.hpp"
#include "tests/support/engine_options.hpp"
#include "tests/support/fake_operator.hpp"
#include "tests/support/temp_dir.hpp"

namespace helmcal::test {

inline const char* kFakeCampaignSteps = R"(
steps:
  - check
  - earth_field: {current_a: 0.5, samples: 2, settle_s: 0, verify_ut: [[0, 0, 0], [30, 0, 0]], max_error_ut: 0.01}
  - prompt: {message: mount, orientation: initial}
  - self_test
  - sweep: {orientation: initial, points: 20, samples: 2, settle_s: 0}
  - prompt: {message: turn z, orientation: z180}
  - sweep: {orientation: z180, points: 20, samples: 2, settle_s: 0}
  - prompt: {message: turn y, orientation: y180}
  - sweep: {orientation: y180, points: 20, samples: 2, settle_s: 0}
  - prompt: {message: turn x, orientation: x180}
  - sweep: {orientation: x180, points: 20, samples: 2, settle_s: 0}
  - combine: {use: four_orientation_average}
  - calibrate
)";

// `metadata` is the procedure's metadata line, e.g. "metadata: {name: engine-test}".
inline std::string fake_campaign_text(const std::string& metadata) { return metadata + kFakeCampaignSteps; }

struct FakeCampaign {
  FakeWorld world;
  FakeSupply supply{world};
  FakeMagnetometer sensor{world, true};
  FakeMagnetometer reference{world, false, sequencer::Vec3(0.2, -0.15, 0.1)};
  FakeFixture fixture{world};
  test_support::FakeOperator op;
  sequencer::Interrupts irq;
  sequencer::Procedure procedure;
  test_support::TempDir scratch;
  std::string dir;  // the run folder: scratch's, removed with it
  Clock* clock = &real_clock();
  sequencer::RunObserver* observer = nullptr;
  // Set: a campaign of two sensors, "adcs" (`sensor`) and "boom" (this one).
  FakeMagnetometer* second_sensor = nullptr;
  // Set: the reference is also the monitor (`monitor: {use: reference}`), moved to this place.
  std::optional<sequencer::Vec3> reference_as_monitor_at_m;

  FakeCampaign(const std::string& name, const std::string& metadata = "metadata: {name: engine-test}")
      : procedure(sequencer::parse_procedure(fake_campaign_text(metadata), "engine-test.yaml")),
        scratch("engine-" + name),
        dir(scratch.path().string()) {}

  // `interrupts`: another operator's Ctrl-C state than `irq` (a resumed run starts with none).
  sequencer::RunSummary run(bool resume = false, std::function<void(int, long)> hook = {}, bool with_fixture = true,
                            sequencer::Interrupts* interrupts = nullptr) {
    sequencer::EngineLab lab{&supply, &sensor, &reference, with_fixture ? &fixture : nullptr,
                             sequencer::Mat3::Identity() * 40.0, 65.0, {}};
    sequencer::EngineOptions o =
        test_support::engine_options(dir, op, interrupts ? *interrupts : irq, *clock);
    o.resume = resume;
    o.config_text = "lab: fake";
    o.config_path = "fake.yaml";
    o.after_point = std::move(hook);
    world.clock = clock;
    o.observer = observer;
    if (second_sensor) lab.sensors = {{"adcs", &sensor}, {"boom", second_sensor}};
    if (reference_as_monitor_at_m) {
      lab.monitor = &reference;
      lab.monitor_is_reference = true;
      lab.monitor_position_m = *reference_as_monitor_at_m;
    }
    sequencer::Engine engine(procedure, lab, o);
    return engine.run();
  }

  // --resume as the CLI does it: refused unless resumable, then run with fresh interrupts.
  sequencer::RunSummary resume() {
    sequencer::Interrupts fresh;
    sequencer::check_resumable(dir, procedure, "lab: fake");
    return run(true, {}, true, &fresh);
  }

  // By orientation ("initial"), or by sensor and orientation ("boom initial") with two sensors.
  std::map<std::string, std::multiset<long>> points_on_disk() const {
    std::map<std::string, std::multiset<long>> out;
    for (const auto& r : runfolder::read_measurements(dir + "/measurements.csv")) {
      if (r.sample == 0) out[second_sensor ? r.sensor + " " + r.orientation : r.orientation].insert(r.point);
    }
    return out;
  }
};

}  // namespace helmcal::test
