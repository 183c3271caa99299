#include "app/cage_input.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <iostream>

#include "common/error.hpp"
#include "sequencer/journal.hpp"

namespace helmcal::app {

runfolder::CageFile read_matching_cage(const std::string& path, const std::string& config_path,
                                       const std::string& config_text, const std::string& command) {
  runfolder::CageFile cage = runfolder::read_cage_file(path);
  const std::string config_hash = sequencer::text_hash(config_text);
  if (cage.lab_config_hash != config_hash) {
    throw InputError(fmt::format("--cage {}: measured with another lab config ({}, hash {}) than {} (hash {}): {} "
                                 "with --config {} or without --cage to measure the Earth field on this one",
                                 path, cage.lab_config, cage.lab_config_hash, config_path, config_hash, command,
                                 cage.lab_config));
  }
  std::error_code ec;
  const auto same_path = [&](const std::string& x) { return std::filesystem::weakly_canonical(x, ec).string(); };
  if (same_path(cage.lab_config) != same_path(config_path)) {
    std::cerr << fmt::format("helmcal {}: warning: --cage {} was measured with the lab config {}, this run uses {} "
                             "(same text, so it is used)\n", command, path, cage.lab_config, config_path);
  }
  return cage;
}

}  // namespace helmcal::app
