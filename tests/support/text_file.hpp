#pragma once
// A file's whole text, and a file written from a text, for tests that look at what a program left.
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace helmcal::test_support {

// The bytes of `path`; empty when it cannot be read (a test then fails on what it expected).
inline std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline void write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

}  // namespace helmcal::test_support
