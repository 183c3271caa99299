#pragma once
// The one way a command opens a lab. A session loads the lab (session/lab_source.hpp), takes the
// lab lock for the whole of its life (a second command on the lab is refused, exit 1, naming
// this one: hardware/lab_lock.hpp), and builds the instruments. Two kinds, by what the command
// may do with the coils:
// - InstrumentSession (check, read, identify, relays): the supply only as a SupplyProbe, which has no way to write
//   a setpoint or turn an output on, so it needs no guardian;
// - CoilSession (run, play, field): the supply as the sequencer drives it, wrapped so that the
//   guardian (session/guardian_client.hpp) starts before the outputs first go on whenever the lab
//   outlives this process and its supply has no device watchdog.
// The commands cannot build instruments any other way: the lab assembly (hardware/assembly) is
// not visible to them (tests/layering, commands_see_no_lab_assembly), and the registry of which
// subcommand drives coils is checked against the binary's own list (tests/reliability/
// lab_session_registry_test.cpp), so a new command cannot forget the lock or the guardian.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hardware/coil_supply.hpp"
#include "hardware/driver_log.hpp"
#include "hardware/fixture_control.hpp"
#include "hardware/lab_config.hpp"
#include "hardware/lab_lock.hpp"
#include "hardware/magnetometer.hpp"
#include "sequencer/engine.hpp"
#include "session/lab_source.hpp"

namespace helmcal::hardware {
struct Lab;
}

namespace helmcal::session {

// Who opens the lab: what a second command, refused, is told it waits for.
struct LabUser {
  std::string command;  // "run", "play", "field", "check", "read"
  std::string run_dir;  // the run folder (guardian.log goes there); empty outside one
};

// The supply as a command that only reads sees it: identity, limits, status and readback.
class SupplyProbe {
 public:
  explicit SupplyProbe(hardware::CoilSupply& supply) : supply_(supply) {}
  std::string describe() const { return supply_.describe(); }
  const hardware::SupplyLimits& limits() const { return supply_.limits(); }
  void configure() { supply_.configure(); }  // connects and checks the device; writes no setpoint
  hardware::SupplyStatus status() { return supply_.status(); }
  hardware::Vec3 read_currents() { return supply_.read_currents(); }
  // What answers on each channel's link; reads only.
  std::vector<hardware::UnitIdentity> identify_units() { return supply_.identify_units(); }
  // The relay board's click test: a polarity relay, only while its channel is at rest (zero
  // current, output off). Never a setpoint or an output.
  std::vector<hardware::RelayAtRest> polarity_relays() { return supply_.polarity_relays(); }
  void set_relay_at_rest(int channel, bool reversed) { supply_.set_relay_at_rest(channel, reversed); }

 private:
  hardware::CoilSupply& supply_;
};

// What both kinds share. Members are destroyed in reverse: the instruments first (a guarded
// supply ramps down and dismisses its guardian), then the lock, then a simulated lab.
class LabSession {
 public:
  LabSession(const LabSession&) = delete;
  LabSession& operator=(const LabSession&) = delete;

  const hardware::LabConfig& config() const { return source_.config(); }
  std::string describe() const { return source_.describe(); }
  hardware::Magnetometer& sensor();  // the primary
  // By its name in the lab config; "sensor" is the primary. InputError naming the lab's sensors.
  hardware::Magnetometer& sensor(const std::string& name);
  std::vector<std::string> sensor_names() const;
  hardware::Magnetometer& reference();
  // The monitor magnetometer (`monitor:` of the lab config), or null when the lab has none. With
  // `use: reference` it is the reference itself (the same object: one port, opened once).
  hardware::Magnetometer* monitor();
  hardware::FixtureControl* fixture();  // null unless a simulated operator turns it

 protected:
  // The drivers log to `log` (null: the default logger, stderr).
  LabSession(const std::optional<std::string>& config_path, const LabUser& user, hardware::DriverLog log,
             const std::string& origin_path);
  ~LabSession();

  LabSource source_;
  hardware::LabLock lock_;
  std::unique_ptr<hardware::Lab> lab_;
};

class InstrumentSession final : public LabSession {
 public:
  InstrumentSession(const std::optional<std::string>& config_path, const LabUser& user);
  SupplyProbe& supply() { return *probe_; }

 private:
  std::unique_ptr<SupplyProbe> probe_;
};

class CoilSession final : public LabSession {
 public:
  // A command with a run folder passes its campaign logger (sequencer/campaign_log.hpp): the
  // drivers' and the guardian's warnings then land in that run's campaign.log.
  // `origin_path`: the config `config_path` is a copy of (a run folder's lab.yaml: LabSource).
  CoilSession(const std::optional<std::string>& config_path, const LabUser& user, hardware::DriverLog log = nullptr,
              const std::string& origin_path = "");

  // True when a guardian will watch the coils (it starts at the first activate()).
  bool guarded() const { return guarded_; }
  hardware::CoilSupply& supply();
  // The instruments for sequencer::Engine, with the coil figures of this lab's config.
  sequencer::EngineLab engine_lab();

 private:
  bool guarded_ = false;
};

}  // namespace helmcal::session
