#pragma once
// The lab lock every command that drives a lab takes right after its lab session is up
// (hardware/lab_lock.hpp): run, field, check and read.
#include <string>

#include "hardware/lab_config.hpp"
#include "hardware/lab_lock.hpp"

namespace helmcal::app {

// Locks every endpoint of `config` for this process. Throws LabBusy (exit 1) naming the holder.
hardware::LabLock lock_lab(const hardware::LabConfig& config, const std::string& command,
                           const std::string& run_folder = {});

}  // namespace helmcal::app
