#include "common/csv_reader.hpp"

#include <gtest/gtest.h>

#include <clocale>
#include <cmath>
#include <string>
#include <vector>

#include "common/error.hpp"

namespace helmcal {
namespace {

std::string error_of(const std::string& text, bool read_numbers = true) {
  try {
    CsvReader csv(text, "t.csv");
    csv.read_header("with x,y");
    const std::size_t x = csv.column("x", "add it"), y = csv.column("y", "add it");
    while (csv.next_row()) {
      if (read_numbers) {
        (void)csv.number(x);
        (void)csv.integer(y);
      }
    }
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(CsvReader, HeaderByNameCommentsAndBlanks) {
  CsvReader csv("\xEF\xBB\xBF# made by hand\n\n  X , note,y\n# between\n1.5, a b ,+2\r\n\n-3e2,,-4\n", "t.csv");
  std::vector<std::string> comments;
  csv.on_comment([&](std::string_view c) { comments.emplace_back(c); });
  csv.read_header("with x,y");
  EXPECT_EQ(csv.header_line(), 3);
  EXPECT_EQ(csv.header_text(), "X , note,y");
  const std::size_t x = csv.column("x", ""), y = csv.column("Y", "");
  EXPECT_EQ(x, 0u);
  EXPECT_EQ(y, 2u);
  EXPECT_FALSE(csv.find_column("z"));
  ASSERT_TRUE(csv.next_row());
  EXPECT_EQ(csv.line_number(), 5);
  EXPECT_DOUBLE_EQ(csv.number(x), 1.5);
  EXPECT_EQ(csv.integer(y), 2);
  EXPECT_EQ(csv.field(1), "a b");
  EXPECT_EQ(csv.row_text(), "1.5, a b ,+2");
  ASSERT_TRUE(csv.next_row());
  EXPECT_EQ(csv.line_number(), 7);
  EXPECT_DOUBLE_EQ(csv.number(x), -300.0);
  EXPECT_EQ(csv.field(1), "");
  EXPECT_FALSE(csv.next_row());
  EXPECT_EQ(comments, (std::vector<std::string>{"# made by hand", "# between"}));
}

TEST(CsvReader, TrailingTextAfterANumberIsRefusedWithFileAndLine) {
  EXPECT_EQ(error_of("x,y\n1,2\n1.2abc,3\n"),
            "t.csv:3: column 'x': '1.2abc' is not a number; fix or remove the row");
  EXPECT_EQ(error_of("x,y\n1,2.5\n"), "t.csv:2: column 'y': '2.5' is not an integer; fix or remove the row");
  EXPECT_EQ(error_of("x,y\n,2\n"), "t.csv:2: column 'x': '' is not a number; fix or remove the row");
  EXPECT_EQ(error_of("x,y\n1,2\n1 2,3\n"), "t.csv:3: column 'x': '1 2' is not a number; fix or remove the row");
}

TEST(CsvReader, ShapeErrorsSayWhatToDo) {
  EXPECT_EQ(error_of("x,z\n1,2\n"), "t.csv:1: missing column 'y' in the header; add it");
  EXPECT_EQ(error_of("# only a comment\n\n"), "t.csv: the file is empty; expected a header row with x,y");
  EXPECT_EQ(error_of("x,y\n1,2\n1,2,3\n", false),
            "t.csv:3: expected 2 fields as in the header, found 3; fix or remove the row");
}

TEST(CsvReader, NumbersIgnoreTheLocale) {
  // A decimal comma locale must not change how "1.5" reads (strtod would).
  const char* previous = std::setlocale(LC_NUMERIC, nullptr);
  const std::string saved = previous ? previous : "C";
  if (std::setlocale(LC_NUMERIC, "de_DE.UTF-8") == nullptr) std::setlocale(LC_NUMERIC, "fr_FR.UTF-8");
  EXPECT_EQ(parse_double("1.5"), 1.5);
  EXPECT_FALSE(parse_double("1,5"));
  std::setlocale(LC_NUMERIC, saved.c_str());
}

TEST(CsvReader, NonFiniteAndSignedNumbers) {
  EXPECT_TRUE(std::isnan(*parse_double("nan")));
  EXPECT_TRUE(std::isinf(*parse_double("-inf")));
  EXPECT_EQ(parse_double("+0.25"), 0.25);
  EXPECT_FALSE(parse_double("+"));
  EXPECT_FALSE(parse_double("0x10"));
  EXPECT_EQ(parse_long("-7"), -7);
  EXPECT_FALSE(parse_long("7.0"));
}

TEST(CsvReader, OpenNamesAMissingFile) {
  try {
    (void)CsvReader::open("/nonexistent/helmcal/d.csv");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/helmcal/d.csv: cannot open"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace helmcal
