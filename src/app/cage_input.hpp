#pragma once
// `--cage FILE` of the commands that take E_hat and K from an earlier run instead of measuring
// them (play, hil).
#include <string>

#include "runfolder/cage_file.hpp"

namespace helmcal::app {

// The cage file, refused (InputError, exit 2) unless it was measured on this lab config's text:
// E_hat and K belong to the coils and the reference as that config describes them, and a changed
// config (another supply, another matrix, a moved reference) makes them wrong without a sign. The
// same text under another path is the same lab: a warning only. `command` ("play") names the
// command in messages.
runfolder::CageFile read_matching_cage(const std::string& path, const std::string& config_path,
                                       const std::string& config_text, const std::string& command);

}  // namespace helmcal::app
