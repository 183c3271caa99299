#pragma once
// An instrument failed. The message names the device, what went wrong and what to check.
#include <string>

#include "common/error.hpp"

namespace helmcal::hardware {

class HardwareError : public JobError {
 public:
  using JobError::JobError;
};

// The operator's lab config asks for something the driver will not do (a current over the limit,
// a register outside the map). Raised before anything is written.
class LimitError : public HardwareError {
 public:
  using HardwareError::HardwareError;
};

}  // namespace helmcal::hardware
