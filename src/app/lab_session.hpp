#pragma once
// The lab a bring-up command drives: the operator's --config, or (without one) the built-in
// simulated lab started in this process. A config that still has a `simulation:` section and no
// `simulation_control` (config/simulated.yaml itself) also starts its simulated lab here: its
// endpoints are only placeholders until a simulator fills them in.
#include <memory>
#include <optional>
#include <string>

#include "hardware/lab_config.hpp"

namespace helmcal::sim {
class SimulatedLab;
}

namespace helmcal::app {

// config/simulated.yaml, found relative to the executable: config/ next to it, else
// ../share/helmcal/config/ (installed, or staged in the build tree). Throws InputError if none is found.
std::string default_lab_config_path();

class LabSession {
 public:
  explicit LabSession(const std::optional<std::string>& config_path);
  ~LabSession();
  LabSession(const LabSession&) = delete;
  LabSession& operator=(const LabSession&) = delete;

  const hardware::LabConfig& config() const { return config_; }
  bool simulated_here() const { return sim_ != nullptr; }
  std::string describe() const;  // "config/simulated.yaml (simulated in this process)"

 private:
  std::unique_ptr<sim::SimulatedLab> sim_;
  hardware::LabConfig config_;
  std::string source_;
};

}  // namespace helmcal::app
