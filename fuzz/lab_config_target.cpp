// Fuzz target: the lab config loader (hardware/lab_config.hpp), through its file entry point as
// `helmcal validate --config` uses it, so YAML syntax errors are part of what is tested.
#include <string>

#include "common/error.hpp"
#include "fuzz/fuzz_support.hpp"
#include "fuzz/fuzz_target.hpp"
#include "hardware/lab_config.hpp"

HELMCAL_FUZZ_TARGET(lab_config) {
  const TempFile file("lab.yaml", as_text(data, size));
  try {
    (void)hardware::load_lab_config(file.path());
  } catch (const InputError&) {
  } catch (const std::exception& e) {
    unexpected("lab_config", e.what());
  }
  return 0;
}
