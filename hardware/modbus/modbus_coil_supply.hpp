#pragma once
// The three-axis coil supply over Modbus (TCP or RTU), driven through a configurable register map.
// Limits are enforced here: per-channel current limit, slew-rate ramp, readback check. Polarity
// relays are switched only at zero current with the output off. Only registers in the map are
// ever written. With a device watchdog in the map, a keep-alive thread feeds it while outputs are
// on, so if this process dies the device turns its outputs off by itself.
#include <memory>

#include "common/clock.hpp"
#include "hardware/coil_supply.hpp"
#include "hardware/driver_log.hpp"
#include "hardware/modbus/supply_config.hpp"

namespace helmcal::hardware {

class ModbusCoilSupply final : public CoilSupply {
 public:
  // Throws InputError if the config fails validate_supply_config (e.g. a register missing).
  // `clock` paces the ramp and the readback settle wait. The link's timeouts and retries, and the
  // watchdog keep-alive, stay in real time: they are about the socket and the device's own timer.
  // `log` gets the retried requests, reconnects and failures to make a channel safe (null: the
  // default logger; a run passes its campaign logger).
  explicit ModbusCoilSupply(SupplyConfig config, Clock& clock = real_clock(), DriverLog log = nullptr);
  ~ModbusCoilSupply() override;  // deactivates if active

  std::string describe() const override;
  const SupplyLimits& limits() const override;

  void configure() override;
  void activate() override;
  void deactivate() noexcept override;

  void set_currents(const Vec3& current_a) override;
  Vec3 read_currents() override;
  Vec3 settled_currents() override;
  CommandedCurrents command_currents(const Vec3& current_a) override;
  SupplyStatus status() override;
  std::vector<UnitIdentity> identify_units() override;
  std::vector<RelayAtRest> polarity_relays() override;
  void set_relay_at_rest(int channel, bool reversed) override;

  // Link statistics, for the report and for fault tests.
  struct LinkStats {
    std::uint64_t requests = 0;
    std::uint64_t failures = 0;    // failed attempts (timeouts, exceptions, broken link)
    std::uint64_t reconnects = 0;
  };
  LinkStats link_stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace helmcal::hardware
