#pragma once
// The one strict CSV reader of every table helmcal reads (calibrate's data, apply's input,
// measurements.csv on resume). The format is the one PyMeasure and spreadsheets write:
//  - lines starting with '#' (after blanks) are comments; blank lines are skipped;
//  - the first other line is the header; columns are found by name (case-insensitive), in any
//    order, so extra bookkeeping columns are tolerated;
//  - fields are split at commas and trimmed of spaces and tabs; quoting is not supported;
//  - numbers are read with std::from_chars: the same on every locale, and the whole field must
//    be the number ("1.2abc" is refused).
// Every error is an InputError "FILE:LINE: what, and what to do".
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace helmcal {

class CsvReader {
 public:
  // `text` is the whole file; `source` names it in messages.
  CsvReader(std::string text, std::string source);
  ~CsvReader();
  // Maps the whole file. Throws InputError "PATH: cannot open ..." when it cannot be read.
  static CsvReader open(const std::string& path);
  // The fields are views into the text held here: not copied, not moved.
  CsvReader(const CsvReader&) = delete;
  CsvReader& operator=(const CsvReader&) = delete;

  // Called with each comment line (trimmed, '#' included) in file order, before the row or
  // header that follows it.
  void on_comment(std::function<void(std::string_view)> handler) { on_comment_ = std::move(handler); }

  // Reads up to the header. Throws "SOURCE: the file is empty; expected a header row <hint>".
  void read_header(std::string_view hint);
  const std::vector<std::string_view>& header() const { return header_; }
  int header_line() const { return header_line_; }
  // The header row's text, trimmed.
  std::string_view header_text() const { return header_text_; }

  std::optional<std::size_t> find_column(std::string_view name) const;
  // Throws "SOURCE:HEADER_LINE: missing column 'NAME' in the header; <hint>".
  std::size_t column(std::string_view name, std::string_view hint) const;

  // Moves to the next data row; false at the end. Throws for a row whose width differs from
  // the header's.
  bool next_row();
  int line_number() const { return line_no_; }
  std::string_view row_text() const { return row_text_; }
  std::string_view field(std::size_t column) const { return fields_[column]; }
  // At least the number of rows left: for reserving the caller's vector.
  std::size_t line_count_bound() const;
  // "SOURCE:LINE: " of the current row, for the caller's own messages.
  std::string where() const;

  // The field as a number (a leading '+' is accepted; "nan" and "inf" are numbers, the caller
  // decides about them). Throws "column 'NAME': 'TEXT' is not a number; fix or remove the row".
  double number(std::size_t column) const;
  // The field as a whole number. Throws "... is not <what>; fix or remove the row".
  long integer(std::size_t column, std::string_view what = "an integer") const;

 private:
  // The next line that is neither blank nor a comment, trimmed; false at the end.
  bool next_content_line(std::string_view& line);

  struct MappedFile {
    void* data = nullptr;
    std::size_t size_bytes = 0;
  };
  CsvReader(MappedFile mapped, std::string source);
  void skip_byte_order_mark();

  std::string owned_;     // the text given to the constructor, or empty
  MappedFile mapped_;     // the file open() mapped, or none
  std::string_view text_;  // either of them
  std::string source_;
  std::size_t pos_ = 0;
  int line_no_ = 0;
  std::function<void(std::string_view)> on_comment_;
  std::vector<std::string_view> header_;
  std::string_view header_text_;
  int header_line_ = 0;
  std::string_view row_text_;
  std::vector<std::string_view> fields_;
};

// Parses all of `text` as a double with std::from_chars (a leading '+' accepted).
std::optional<double> parse_double(std::string_view text);
std::optional<long> parse_long(std::string_view text);

}  // namespace helmcal
