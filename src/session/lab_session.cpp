#include "session/lab_session.hpp"

#include <unistd.h>

#include <filesystem>

#include "hardware/assembly/lab.hpp"
#include "hardware/assembly/lab_with_operator.hpp"
#include "common/error.hpp"
#include "hardware/modbus/supply_config.hpp"
#include "session/guardian_client.hpp"

namespace helmcal::session {

namespace {

hardware::LabLock lock_lab(const hardware::LabConfig& config, const LabUser& user) {
  hardware::LockHolder me;
  me.pid = static_cast<long>(::getpid());
  me.command = user.command;
  me.run_folder = user.run_dir;
  return hardware::LabLock(hardware::lab_endpoints(config), me, hardware::lock_runtime_dir());
}

}  // namespace

// The lock before any instrument is built: a refused command has opened nothing.
LabSession::LabSession(const std::optional<std::string>& config_path, const LabUser& user, hardware::DriverLog log,
                       const std::string& origin_path)
    : source_(config_path, origin_path),
      lock_(lock_lab(source_.config(), user)),
      lab_(std::make_unique<hardware::Lab>(sim::make_lab_with_operator(source_.config(), std::move(log)))) {}

LabSession::~LabSession() = default;

hardware::Magnetometer& LabSession::sensor() { return lab_->sensor(); }

hardware::Magnetometer& LabSession::sensor(const std::string& name) {
  for (const auto& s : lab_->sensors) {
    if (s.name == name) return *s.device;
  }
  if (name == hardware::kSingleSensorName) return lab_->sensor();
  std::string names;
  for (const auto& s : lab_->sensors) names += (names.empty() ? "" : ", ") + s.name;
  throw InputError("the lab " + describe() + " has no sensor '" + name + "'; its sensors: " + names);
}

std::vector<std::string> LabSession::sensor_names() const {
  std::vector<std::string> out;
  for (const auto& s : lab_->sensors) out.push_back(s.name);
  return out;
}
hardware::Magnetometer& LabSession::reference() { return *lab_->reference; }
hardware::Magnetometer* LabSession::monitor() {
  if (config().monitor && config().monitor->is_reference) return lab_->reference.get();
  return lab_->monitor.get();
}
hardware::FixtureControl* LabSession::fixture() { return lab_->fixture.get(); }

InstrumentSession::InstrumentSession(const std::optional<std::string>& config_path, const LabUser& user)
    : LabSession(config_path, user, nullptr, ""), probe_(std::make_unique<SupplyProbe>(*lab_->supply)) {}

CoilSession::CoilSession(const std::optional<std::string>& config_path, const LabUser& user, hardware::DriverLog log,
                         const std::string& origin_path)
    : LabSession(config_path, user, log, origin_path) {
  // A lab simulated in this process dies with it: only a lab that outlives us needs a guardian.
  guarded_ = !source_.simulated_here() && hardware::needs_guardian(config().supply);
  if (!guarded_) return;
  // Without a run folder (field) the guardian's log goes beside the locks, where the next
  // command's refusal and the operator can find it.
  const std::string log_dir = user.run_dir.empty() ? hardware::lock_runtime_dir() : user.run_dir;
  lab_->supply = std::make_unique<GuardedSupply>(
      std::move(lab_->supply), GuardianLaunch{source_.path(), origin_path, user.run_dir,
                                              (std::filesystem::path(log_dir) / "guardian.log").string(),
                                              lock_.descriptors(), std::move(log)});
}

hardware::CoilSupply& CoilSession::supply() { return *lab_->supply; }

sequencer::EngineLab CoilSession::engine_lab() {
  sequencer::EngineLab lab;
  lab.supply = lab_->supply.get();
  lab.sensor = &lab_->sensor();
  for (const auto& s : lab_->sensors) lab.sensors.push_back({s.name, s.device.get()});
  lab.reference = lab_->reference.get();
  lab.monitor = monitor();
  if (config().monitor) {
    lab.monitor_position_m = config().monitor->position_m;
    lab.monitor_is_reference = config().monitor->is_reference;
  }
  lab.fixture = lab_->fixture.get();
  lab.configured_matrix_ut_per_a = config().coils.matrix_ut_per_a;
  lab.earth_field_max_ut = config().coils.earth_field_max_ut;
  return lab;
}

}  // namespace helmcal::session
