#pragma once
// The reference magnetometer at the coil centre (the paper's VEMA), simulated on a
// pseudo-terminal: the field where it stands (World::field_at_reference_ut(), the centre until
// an operator moves it) + its offset + noise, in nT, speaking the reference
// line protocol of docs/protocols.md. Its offset is the error that leaves the paper's residual.
#include <cstdint>
#include <memory>
#include <string>

#include <yaml-cpp/yaml.h>

#include "hardware/sim/serial_faults.hpp"
#include "hardware/sim/world.hpp"

namespace helmcal::sim {

struct SimReferenceConfig {
  Vec3 offset_ut{0.2, -0.15, 0.1};
  double noise_ut = 0.01;
  double rate_hz = 20;
  std::uint64_t seed = 2;
  bool streaming = true;        // streams from the start; STREAM OFF leaves only query replies
  std::string link_path;        // optional stable symlink to the slave
  SerialFaults faults;          // overflow is ignored
};

// The `simulation.reference:` section. Unknown keys are InputErrors.
SimReferenceConfig parse_sim_reference_config(const YAML::Node& node, const std::string& file);

class SimReferenceDevice {
 public:
  SimReferenceDevice(World& world, SimReferenceConfig config);
  ~SimReferenceDevice();
  SimReferenceDevice(const SimReferenceDevice&) = delete;
  SimReferenceDevice& operator=(const SimReferenceDevice&) = delete;

  void start();
  void stop();
  std::string path() const;
  void set_faults(const SerialFaults& f);
  SerialFaults faults() const;
  const SimReferenceConfig& config() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace helmcal::sim
