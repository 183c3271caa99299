#pragma once
// The serving loop of `helmcal hil` (docs/hil.md): one client at a time over the line protocol
// (sequencer/hil_protocol.hpp), its fields checked (sequencer/hil_reach.hpp) and applied to the
// supply, the sensor's and the reference's samples pushed back as they come. A client that goes
// silent for the client timeout, or disconnects, gets the coils ramped to zero and the outputs
// off; the server then waits for the next one. Every way out of serve_hil leaves the outputs off.
#include <spdlog/logger.h>

#include <functional>
#include <optional>
#include <string>

#include "common/clock.hpp"
#include "live/hil_socket.hpp"
#include "sequencer/ambient_watch.hpp"
#include "sequencer/hil_reach.hpp"
#include "sequencer/interrupts.hpp"
#include "sequencer/step_context.hpp"

namespace helmcal::live {

// One set, as the server saw it: what the recording (hil.csv) keeps. Times are seconds on the
// run's clock from the start of serving; NaN where a value does not exist (a refused set applies
// nothing).
struct HilSetEvent {
  long client = 0;           // which client of the run (1, 2, ...)
  std::string id;            // the client's command id
  double client_t_s = 0.0;   // the client's own time of the field
  double received_t_s = 0.0;
  // The supply's last setpoint write answered (NaN: the set waited for the coils to settle, as a
  // connection's first does, or was refused), then its statuses read after it (the reply goes out).
  double written_t_s = 0.0;
  double applied_t_s = 0.0;
  hardware::Vec3 field_ut = hardware::Vec3::Zero();
  hardware::Vec3 set_a = hardware::Vec3::Zero();
  hardware::Vec3 read_a = hardware::Vec3::Zero();
  bool applied = false;
  std::string result;        // "applied", or the refusal's code (out_of_reach, rate_above_budget, fault)
  std::string refusal;       // why not, when not applied
  // An applied set: the reference's and the sensor's last samples while its field was held (the
  // next set came, or the client ended), NaN when none came after it was applied; and when the
  // hold ended. A refused set is told at once, an applied one when its hold ends.
  double held_until_t_s = 0.0;
  double reference_t_s = 0.0;
  hardware::Vec3 reference_ut = hardware::Vec3::Zero();
  double sensor_t_s = 0.0;
  hardware::Vec3 sensor_ut = hardware::Vec3::Zero();
  // With a monitor: the filtered ambient change d when the set was decided (what `ambient: cancel`
  // took out of it); NaN before the monitor's first usable sample.
  std::optional<hardware::Vec3> ambient_ut;
};

// The monitor during serving (docs/hil.md, "The ambient field"): without a baseline (no monitor,
// or E_hat and K from a cage file) nothing is read.
struct HilAmbientOptions {
  sequencer::AmbientPolicy policy;                    // off, watch or cancel, and its threshold and filter
  std::optional<sequencer::MonitorBaseline> baseline;  // E_m and K_m by the earth_field step
  std::chrono::milliseconds settle{20};               // hil.monitor_settle_ms
};

struct HilServeOptions {
  std::string token;
  std::string run_dir;
  double budget_hz = 0.0;
  int client_timeout_ms = 500;
  std::optional<long> max_clients;   // end once this many clients have come and gone
  std::optional<double> wait_s;      // end when no client connects within this (after the last one)
  sequencer::hil::Reach reach;
  HilAmbientOptions ambient;
  Clock* clock = &real_clock();
  spdlog::logger* log = nullptr;
  sequencer::Interrupts* interrupts = nullptr;  // Ctrl-C or SIGTERM: stop serving
  std::function<void(const HilSetEvent&)> on_set;          // each set, applied or refused
  std::function<void(long client, double t_s, double zero_after_s)> on_timeout;  // a silent client dropped
};

struct HilOutcome {
  long clients = 0;
  long updates = 0;
  long refused = 0;
  long timeouts = 0;
  std::string ended;  // why serving ended: "stopped by the operator", "no client within ...", ...
};

// Throws HardwareError when the supply fails (after bringing it to zero, outputs off, as far as it
// still answers).
HilOutcome serve_hil(HilListener& listener, const sequencer::EngineLab& lab, const HilServeOptions& options);

}  // namespace helmcal::live
