#pragma once
// What the guardian does once the command it watched died without a clean exit (src/app/
// cmd_guard.cpp): it reconnects with the lab config through the same lab-building code every
// session uses (it holds the dead command's lab lock by the descriptors it inherited, so it takes
// none of its own), ramps every channel to zero at the slew limit from what the device measures,
// turns the outputs off (polarity relays are never touched) and verifies by readback.
#include <functional>
#include <string>

namespace helmcal::session {

struct SafeOutcome {
  bool safe = false;   // the device confirms: outputs off, every readback within tolerance
  std::string detail;  // what it found and left, or why it could not
};

// `log` gets each step as it happens. Throws only what opening the config throws. `origin_path`:
// the config `config_path` is a copy of (a run resumed from its folder's lab.yaml: LabSource).
SafeOutcome make_coils_safe(const std::string& config_path, const std::function<void(const std::string&)>& log,
                            const std::string& origin_path = "");

}  // namespace helmcal::session
