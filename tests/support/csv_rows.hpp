#pragma once
// What a program left in a CSV file it appends to (measurements.csv): how many data rows, and the
// first column of each, checking on the way that every row is whole.
#include <algorithm>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/text_file.hpp"

namespace helmcal::test_support {

// The rows after the column header, "#" comment lines and blank lines left out; 0 for a missing
// file.
inline long csv_data_rows(const std::filesystem::path& csv) {
  std::istringstream in(read_text(csv));
  long rows = 0;
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && line[0] != '#') ++rows;
  return rows > 0 ? rows - 1 : 0;  // minus the column header
}

// The whole numbers in the first column of the rows after the header (the first line), each row
// checked to be as wide as the header and the file to end in a newline: a torn row fails the
// test. None for a missing file.
inline std::vector<long> csv_first_column(const std::filesystem::path& csv) {
  std::vector<long> out;
  if (!std::filesystem::exists(csv)) return out;
  const std::string text = read_text(csv);
  EXPECT_TRUE(text.empty() || text.back() == '\n') << csv << " ends in a partial line";
  std::istringstream in(text);
  long header_commas = -1;
  long line_number = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_number;
    const long commas = std::count(line.begin(), line.end(), ',');
    if (header_commas < 0) {
      header_commas = commas;
      continue;
    }
    EXPECT_EQ(commas, header_commas) << csv << ":" << line_number << ": " << line;
    out.push_back(std::stol(line.substr(0, line.find(','))));
  }
  return out;
}

}  // namespace helmcal::test_support
