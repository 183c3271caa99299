#pragma once
// The parent's side of the guardian (docs/reliability.md, "The guardian"). A supply without a
// device watchdog keeps its current when helmcal dies by SIGKILL, the OOM killer or a closed SSH
// session: nothing in the dying process can run. So before the outputs first go on, helmcal
// starts `helmcal guard`, a small process in its own session (a closed terminal does not reach
// it), joined by a socket pair (a pipe both ways: its "ready", our reports). We tell it each
// change of the outputs; on a clean exit, with the coils verified safe, we say "bye" and it ends.
// If the socket closes without that, the guardian reconnects with the lab config and makes the
// coils safe itself (src/app/cmd_guard.cpp).
#include <sys/types.h>

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "hardware/coil_supply.hpp"
#include "hardware/driver_log.hpp"

namespace helmcal::session {

struct GuardianLaunch {
  std::string config_path;        // the lab config it reconnects with (the same file `run` read)
  std::string config_origin;      // set when config_path is a run folder's copy: its original
  std::string run_dir;            // guardian.log and its journal record go here; empty: no run folder
  std::string log_path;           // where guardian.log goes (in run_dir, else the runtime folder)
  std::vector<int> inherited_fds; // the lab lock's descriptors: the lab stays locked until it is done
  hardware::DriverLog log;        // its start and a slow end (null: the default logger)
};

// A running guardian. The destructor ends it: "bye" if said_safe() was called, else it is left to
// make the coils safe, and waited for (bounded), so that the lab lock is released after it.
class Guardian {
 public:
  // Starts it and waits (5 s at most) for its "ready". Throws HardwareError if it does not start:
  // the outputs must not go on unguarded.
  explicit Guardian(const GuardianLaunch& launch);
  ~Guardian();
  Guardian(const Guardian&) = delete;
  Guardian& operator=(const Guardian&) = delete;

  // One line to its log ("outputs on"). Never throws, never raises SIGPIPE.
  void report(std::string_view line) noexcept;
  // The coils are verified safe: say "bye" on destruction instead of leaving it to act.
  void said_safe() noexcept { safe_ = true; }
  pid_t pid() const { return pid_; }

 private:
  pid_t pid_ = -1;
  int fd_ = -1;
  bool safe_ = false;
  hardware::DriverLog log_;
};

// The supply as the sequencer sees it, with a guardian started before its outputs first go on.
class GuardedSupply final : public hardware::CoilSupply {
 public:
  GuardedSupply(std::unique_ptr<hardware::CoilSupply> inner, GuardianLaunch launch);
  ~GuardedSupply() override;

  std::string describe() const override { return inner_->describe(); }
  const hardware::SupplyLimits& limits() const override { return inner_->limits(); }
  void configure() override { inner_->configure(); }
  void activate() override;
  void deactivate() override;
  void set_currents(const hardware::Vec3& current_a) override;
  // Forwarded, not left to the base class: its fallback settles, which would cap a guarded lab's
  // hardware-in-the-loop rate at the settling time instead of the link's.
  hardware::CommandedCurrents command_currents(const hardware::Vec3& current_a) override;
  hardware::Vec3 read_currents() override { return inner_->read_currents(); }
  hardware::Vec3 settled_currents() override { return inner_->settled_currents(); }
  hardware::SupplyStatus status() override { return inner_->status(); }
  std::vector<hardware::UnitIdentity> identify_units() override { return inner_->identify_units(); }
  std::vector<hardware::RelayAtRest> polarity_relays() override { return inner_->polarity_relays(); }
  void set_relay_at_rest(int channel, bool reversed) override { inner_->set_relay_at_rest(channel, reversed); }

 private:
  // Tells the guardian the currents about to be asked for, before the supply is.
  void report_currents(const hardware::Vec3& current_a);

  std::unique_ptr<hardware::CoilSupply> inner_;
  GuardianLaunch launch_;
  std::unique_ptr<Guardian> guardian_;
};

}  // namespace helmcal::session
