#include "app/lab_lock_scope.hpp"

#include <unistd.h>

namespace helmcal::app {

hardware::LabLock lock_lab(const hardware::LabConfig& config, const std::string& command,
                           const std::string& run_folder) {
  hardware::LockHolder me;
  me.pid = static_cast<long>(::getpid());
  me.command = command;
  me.run_folder = run_folder;
  return hardware::LabLock(hardware::lab_endpoints(config), me, hardware::lock_runtime_dir());
}

}  // namespace helmcal::app
