#pragma once
// The two kinds of failure an operator must tell apart, and the exit code each maps to.
#include <stdexcept>
#include <string>

namespace helmcal {

// Bad input: a file, an option or a procedure the operator must fix. Exit code 2.
// The message names the file (and line) and says what to change.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The job could not be done: an instrument failed, a fit was rejected. Exit code 1.
// The message names the device and what to check.
class JobError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr int kExitDone = 0;
inline constexpr int kExitFailed = 1;
inline constexpr int kExitBadInput = 2;

}  // namespace helmcal
