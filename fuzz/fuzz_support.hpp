#pragma once
// Helpers shared by the fuzz targets: a private temp file for parsers that only take a path, and
// the rule of what a parser may do with bad input.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>

namespace helmcal::fuzz {

// A file holding `bytes`, removed again when this goes out of scope. One per process and name, so
// parallel fuzzers (and parallel ctest runs) do not share it.
class TempFile {
 public:
  TempFile(std::string_view name, std::string_view bytes)
      : path_(std::filesystem::temp_directory_path() /
              ("helmcal-fuzz-" + std::to_string(::getpid()) + "-" + std::string(name))) {
    std::ofstream out(path_, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  }
  ~TempFile() {
    std::error_code ignored;
    std::filesystem::remove(path_, ignored);
  }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  std::string path() const { return path_.string(); }

 private:
  std::filesystem::path path_;
};

// Thrown (in the replay test build) when a target meets something it must not.
class FuzzFinding : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

// A parser given bad input must refuse it with the documented exception; anything else escaping
// (std::out_of_range, YAML::Exception, std::bad_alloc ...) is a finding. Under libFuzzer abort()
// makes it save the input; in the replay test a FuzzFinding fails the test naming the input.
[[noreturn]] inline void unexpected(std::string_view target, std::string_view what) {
  const std::string message = "fuzz target " + std::string(target) + ": " + std::string(what);
#ifdef HELMCAL_LIBFUZZER
  std::fprintf(stderr, "%s\n", message.c_str());
  std::abort();
#else
  throw FuzzFinding(message);
#endif
}

}  // namespace helmcal::fuzz
