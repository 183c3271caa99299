#pragma once
// How the run folder's CSV files write a header and a number, once for all of them.
#include <array>
#include <charconv>
#include <cstddef>
#include <string>

namespace helmcal::runfolder {

// "a,b,c": a file's column names as its header line (without the newline).
template <std::size_t N>
std::string csv_header(const std::array<const char*, N>& columns) {
  std::string line;
  for (const char* c : columns) line += (line.empty() ? "" : ",") + std::string(c);
  return line;
}

// ",<v>" in the shortest text that reads back as the same double (std::to_chars without a
// precision), so a file read back computes with the doubles that were written.
inline void append_exact_number(std::string& out, double v) {
  char buf[32];
  const auto end = std::to_chars(buf, buf + sizeof buf, v).ptr;
  out += ',';
  out.append(buf, end);
}

}  // namespace helmcal::runfolder
