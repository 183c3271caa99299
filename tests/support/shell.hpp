#pragma once
// Third-party clients such as Debian's mbpoll, run with run_shell (tests/support/subprocess.hpp).
#include <cstdlib>
#include <string>

namespace helmcal::testing {

inline bool have_program(const std::string& name) {
  return std::system(("command -v " + name + " >/dev/null 2>&1").c_str()) == 0;
}

// Debian's mbpoll in RTU mode on `device` as the simulated units speak it (115200 8N1, unit 1,
// 0-based references, one poll), with `args` (e.g. "-t 4 -r 9" and a value to write).
inline std::string mbpoll_rtu(const std::string& device, const std::string& args) {
  return "timeout 20 mbpoll -m rtu -b 115200 -P none -a 1 -0 -1 -o 1 " + args + " " + device;
}

}  // namespace helmcal::testing
