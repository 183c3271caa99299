#pragma once
namespace helmcal {
// The software version recorded in run folders and reports.
const char* version();
}  // namespace helmcal
