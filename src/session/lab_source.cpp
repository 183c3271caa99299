#include "session/lab_source.hpp"

#include <filesystem>

#include <unistd.h>

#include "common/error.hpp"
#include "hardware/sim/simulated_lab.hpp"

namespace helmcal::session {

namespace fs = std::filesystem;

std::string default_lab_config_path() {
  // Relative to the executable only, never to the source tree: an installed helmcal
  // (<prefix>/bin/helmcal) finds <prefix>/share/helmcal, and the build tree stages its share
  // folder at the same place relative to build/src/app/helmcal (src/app/CMakeLists.txt).
  std::vector<fs::path> candidates;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    candidates.push_back(exe.parent_path() / "config" / "simulated.yaml");
    candidates.push_back(exe.parent_path().parent_path() / "share" / "helmcal" / "config" / "simulated.yaml");
  }
  for (const auto& c : candidates) {
    if (fs::is_regular_file(c, ec)) return c.string();
  }
  std::string looked;
  for (const auto& c : candidates) looked += (looked.empty() ? "" : ", ") + c.string();
  throw InputError("no --config given and the built-in simulated lab config is missing (looked in " + looked +
                   "); give --config FILE");
}

LabSource::LabSource(const std::optional<std::string>& config_path, const std::string& origin_path) {
  source_ = config_path ? *config_path : default_lab_config_path();
  hardware::LabConfig loaded = hardware::load_lab_config(source_, origin_path);
  const bool has_simulation = loaded.simulation && loaded.simulation.IsMap();
  if (has_simulation && !loaded.simulation_control) {
    sim_ = std::make_unique<sim::SimulatedLab>(loaded);
    sim_->start();
    config_ = sim_->lab_config();
  } else {
    config_ = std::move(loaded);
  }
}

LabSource::~LabSource() = default;

std::string LabSource::describe() const {
  return source_ + (sim_ ? " (simulated in this process)" : "");
}

}  // namespace helmcal::session
