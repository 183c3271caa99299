#include "common/csv_reader.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstring>

#include "common/error.hpp"

namespace helmcal {

namespace {

std::string_view trim(std::string_view s) {
  auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; };
  while (!s.empty() && blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && blank(s.back())) s.remove_suffix(1);
  return s;
}

void split(std::string_view line, std::vector<std::string_view>& fields) {
  fields.clear();
  for (;;) {
    const std::size_t comma = line.find(',');
    fields.push_back(trim(line.substr(0, comma)));
    if (comma == std::string_view::npos) return;
    line.remove_prefix(comma + 1);
  }
}

bool same_name(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    auto low = [](char c) { return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c; };
    if (low(a[i]) != low(b[i])) return false;
  }
  return true;
}

template <class T>
std::optional<T> parse_all(std::string_view text) {
  // from_chars refuses a leading '+', which spreadsheets and printf("%+g") write.
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  if (text.empty()) return std::nullopt;
  T value{};
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end) return std::nullopt;
  return value;
}

}  // namespace

std::optional<double> parse_double(std::string_view text) { return parse_all<double>(text); }
std::optional<long> parse_long(std::string_view text) { return parse_all<long>(text); }

CsvReader::CsvReader(std::string text, std::string source)
    : owned_(std::move(text)), text_(owned_), source_(std::move(source)) {
  skip_byte_order_mark();
}

CsvReader::CsvReader(MappedFile mapped, std::string source)
    : mapped_(mapped), text_(static_cast<const char*>(mapped.data), mapped.size_bytes), source_(std::move(source)) {
  skip_byte_order_mark();
}

CsvReader::~CsvReader() {
  if (mapped_.data != nullptr) ::munmap(mapped_.data, mapped_.size_bytes);
}

void CsvReader::skip_byte_order_mark() {
  if (text_.substr(0, 3) == "\xEF\xBB\xBF") pos_ = 3;  // as Excel writes
}

CsvReader CsvReader::open(const std::string& path) {
  // Mapped, not read: a copy of a file of megabytes costs more in fresh pages than the parsing
  // itself (profiled on `helmcal calibrate` with 1e5 rows). The files read here are not
  // written while they are read (a file cut meanwhile would stop the process with SIGBUS).
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw InputError(fmt::format("{}: cannot open the file ({}); check the path", path, std::strerror(errno)));
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const int saved = errno;
    ::close(fd);
    throw InputError(fmt::format("{}: cannot read the file ({}); check it", path, std::strerror(saved)));
  }
  if (!S_ISREG(st.st_mode)) {  // a pipe (/dev/stdin) cannot be mapped: read it
    std::string text;
    char buf[1 << 16];
    for (;;) {
      const ssize_t n = ::read(fd, buf, sizeof buf);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) {
        const int saved = errno;
        ::close(fd);
        throw InputError(fmt::format("{}: cannot read the file ({}); check it", path, std::strerror(saved)));
      }
      if (n == 0) break;
      text.append(buf, static_cast<std::size_t>(n));
    }
    ::close(fd);
    return CsvReader(std::move(text), path);
  }
  MappedFile mapped;
  if (st.st_size > 0) {
    void* data = ::mmap(nullptr, static_cast<std::size_t>(st.st_size), PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
    if (data == MAP_FAILED) {
      const int saved = errno;
      ::close(fd);
      throw InputError(fmt::format("{}: cannot read the file ({}); check it", path, std::strerror(saved)));
    }
    mapped = {data, static_cast<std::size_t>(st.st_size)};
  }
  ::close(fd);  // the mapping stays valid
  return CsvReader(mapped, path);
}

bool CsvReader::next_content_line(std::string_view& line) {
  while (pos_ < text_.size()) {
    const std::size_t nl = text_.find('\n', pos_);
    const std::size_t end = nl == std::string::npos ? text_.size() : nl;
    const std::string_view raw = text_.substr(pos_, end - pos_);
    pos_ = nl == std::string::npos ? text_.size() : nl + 1;
    ++line_no_;
    const std::string_view t = trim(raw);
    if (t.empty()) continue;
    if (t.front() == '#') {
      if (on_comment_) on_comment_(t);
      continue;
    }
    line = t;
    return true;
  }
  return false;
}

void CsvReader::read_header(std::string_view hint) {
  std::string_view line;
  if (!next_content_line(line)) throw InputError(fmt::format("{}: the file is empty; expected a header row {}", source_, hint));
  header_text_ = line;
  header_line_ = line_no_;
  split(line, header_);
}

std::optional<std::size_t> CsvReader::find_column(std::string_view name) const {
  for (std::size_t i = 0; i < header_.size(); ++i) {
    if (same_name(header_[i], name)) return i;
  }
  return std::nullopt;
}

std::size_t CsvReader::column(std::string_view name, std::string_view hint) const {
  if (const auto c = find_column(name)) return *c;
  throw InputError(fmt::format("{}:{}: missing column '{}' in the header; {}", source_, header_line_, name, hint));
}

bool CsvReader::next_row() {
  std::string_view line;
  if (!next_content_line(line)) return false;
  row_text_ = line;
  split(line, fields_);
  if (fields_.size() != header_.size()) {
    throw InputError(fmt::format("{}expected {} fields as in the header, found {}; fix or remove the row", where(),
                                 header_.size(), fields_.size()));
  }
  return true;
}

std::size_t CsvReader::line_count_bound() const {
  return static_cast<std::size_t>(std::count(text_.begin() + static_cast<std::ptrdiff_t>(pos_), text_.end(), '\n')) + 1;
}

std::string CsvReader::where() const { return fmt::format("{}:{}: ", source_, line_no_); }

double CsvReader::number(std::size_t column) const {
  if (const auto v = parse_double(fields_[column])) return *v;
  throw InputError(fmt::format("{}column '{}': '{}' is not a number; fix or remove the row", where(), header_[column],
                               fields_[column]));
}

long CsvReader::integer(std::size_t column, std::string_view what) const {
  if (const auto v = parse_long(fields_[column])) return *v;
  throw InputError(fmt::format("{}column '{}': '{}' is not {}; fix or remove the row", where(), header_[column],
                               fields_[column], what));
}

}  // namespace helmcal
