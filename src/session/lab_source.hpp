#pragma once
// Where a command's lab comes from: the operator's --config, or (without one) the built-in
// simulated lab started in this process. A config that still has a `simulation:` section and no
// `simulation_control` (config/simulated.yaml itself) also starts its simulated lab here: its
// endpoints are only placeholders until a simulator fills them in. It opens no instrument: the
// lab sessions (session/lab_session.hpp) do that, under the lab's lock.
#include <memory>
#include <optional>
#include <string>

#include "hardware/lab_config.hpp"

namespace helmcal::sim {
class SimulatedLab;
}

namespace helmcal::session {

// config/simulated.yaml, found relative to the executable: config/ next to it, else
// ../share/helmcal/config/ (installed, or staged in the build tree). Throws InputError if none is found.
std::string default_lab_config_path();

class LabSource {
 public:
  // `origin_path`: the config `config_path` is a copy of (hardware::load_lab_config).
  explicit LabSource(const std::optional<std::string>& config_path, const std::string& origin_path = "");
  ~LabSource();
  LabSource(const LabSource&) = delete;
  LabSource& operator=(const LabSource&) = delete;

  const hardware::LabConfig& config() const { return config_; }
  const std::string& path() const { return source_; }
  // A lab simulated in this process dies with it: it needs no guardian.
  bool simulated_here() const { return sim_ != nullptr; }
  std::string describe() const;  // "config/simulated.yaml (simulated in this process)"

 private:
  std::unique_ptr<sim::SimulatedLab> sim_;
  hardware::LabConfig config_;
  std::string source_;
};

}  // namespace helmcal::session
