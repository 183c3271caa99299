#pragma once
// One definition of a fuzz target serves two builds:
//  - the libFuzzer build (fuzz/CMakeLists.txt, clang, HELMCAL_LIBFUZZER defined) gets the
//    LLVMFuzzerTestOneInput entry point, one executable per target;
//  - the normal gcc build of test_reliability includes every target file into one translation
//    unit (tests/reliability/fuzz_replay_test.cpp), where each target registers itself by name so
//    the replay test runs every saved corpus and regression input through the same code.
// So a crash the fuzzer once found stays fixed in the ordinary test suite.
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <string_view>

namespace helmcal::fuzz {

using TargetFunction = int (*)(const std::uint8_t* data, std::size_t size);

inline std::map<std::string, TargetFunction>& registry() {
  static std::map<std::string, TargetFunction> targets;
  return targets;
}

struct Registration {
  Registration(const char* name, TargetFunction f) { registry()[name] = f; }
};

inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

}  // namespace helmcal::fuzz

#ifdef HELMCAL_LIBFUZZER
#define HELMCAL_FUZZ_ENTRY(name)                                                            \
  extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {      \
    return helmcal::fuzz::target_##name(data, size);                                        \
  }
#else
#define HELMCAL_FUZZ_ENTRY(name) \
  static const helmcal::fuzz::Registration registration_##name{#name, &helmcal::fuzz::target_##name};
#endif

// Usage: HELMCAL_FUZZ_TARGET(bridge_line) { ... return 0; }
#define HELMCAL_FUZZ_TARGET(name)                                              \
  namespace helmcal::fuzz {                                                    \
  int target_##name(const std::uint8_t* data, std::size_t size);               \
  }                                                                            \
  HELMCAL_FUZZ_ENTRY(name)                                                     \
  int helmcal::fuzz::target_##name(const std::uint8_t* data, std::size_t size)
