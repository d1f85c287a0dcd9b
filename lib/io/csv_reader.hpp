#pragma once
// The twin of CsvWriter: CSV text read row by row, with one number grammar
// and one form of error ("FILE:LINE:COL: what was expected") for every
// reader of tsp (position logs, run folders, pose logs, frame times).
//
//   CsvReader csv(text, "own.csv");
//   const std::vector<std::string_view> names = csv.read_header();  // throws on an empty file
//   while (csv.next()) {
//     if (csv.size() != names.size()) csv.fail(0, "expected 4 fields");
//     const double t = csv.number(0, "t");                    // the one number grammar
//   }
//
// What it skips: a UTF-8 byte-order mark, blank lines and '#' comment lines
// (indented or not). Line ends are "\n" or "\r\n". Cells are trimmed of
// spaces and tabs; a trailing delimiter makes a last, empty cell. With the
// delimiter ' ', cells are separated by runs of spaces and tabs instead
// (TUM trajectories and other whitespace-separated text), and no cell is empty. Columns in
// errors are 1-based field numbers, not character offsets: a reader says
// "column 3" and means the third field, whatever the widths before it.
// Common mistake: keeping a cell's string_view past the next call of next();
// the views point into the text, which must outlive the reader, but the
// vector holding them is reused row by row.

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace tsp {

/// What parse_number made of a cell.
enum class NumberParse : unsigned char {
  Ok,         ///< a finite number
  Malformed,  ///< not a decimal number at all ("abc", "1,5", "", "1e")
  NotFinite,  ///< "nan", "inf", or a number too large for a double
};

/// The number grammar of every tsp input: what std::from_chars reads in its
/// general format (fixed or scientific, '.' as the decimal point, no
/// locale), with an optional leading '+', the whole cell and nothing else.
/// Values below the smallest double read as the nearest one (or zero).
inline NumberParse parse_number(std::string_view cell, double& value);

/// The delimiter of delimited text, from its header (the first line that is
/// not blank or a '#' comment) and the next rows: ',', '\t' or ';' when the
/// header has it and each of up to five rows after it as often (the most
/// frequent such wins, comma first on a tie); failing that, the one the
/// header has most (the reader then names the row that disagrees); without
/// any, ' ' (runs of spaces and tabs) when the header has two or more such
/// fields; otherwise ','. Quotes are not parsed: a delimiter inside quotes
/// splits the cell.
char detect_delimiter(std::string_view text);

/// ',' '\t' ';' ' ' for "comma", "tab", "semicolon", "space"; 0 for "auto".
/// Throws ConfigError naming the key `delimiter` for anything else.
char delimiter_char(std::string_view name);
/// The name delimiter_char reads back ("auto" for 0).
const char* delimiter_name(char delimiter);

class CsvReader {
 public:
  /// `text` must outlive the reader; `name` is the file for messages.
  CsvReader(std::string_view text, std::string name, char delimiter = ',');
  /// A reader of a piece of a file, `lines_before` lines into it (its line
  /// numbers count from there; a reader per piece reads a file in parallel).
  CsvReader(std::string_view piece, std::string name, char delimiter, std::size_t lines_before)
      : text_(piece), name_(std::move(name)), delimiter_(delimiter), line_no_(lines_before) {}

  /// Moves to the next data line and splits it; false at the end.
  bool next();
  /// The first data line, split: the header. Throws InputError ("empty file;
  /// expected <what>") when there is none.
  std::vector<std::string_view> read_header(std::string_view what = "a header row");

  /// Cells of the current line (trimmed), and how many there are.
  std::span<const std::string_view> cells() const { return {cells_.data(), count_}; }
  std::size_t size() const { return count_; }
  /// Cell `i` (0-based) of the current line; empty past the last.
  std::string_view cell(std::size_t i) const { return i < count_ ? cells_[i] : std::string_view(); }
  /// The current line as it stands in the file (without its line end).
  std::string_view line_text() const { return line_; }

  /// Cell `i` as a number; throws InputError at its line and column, naming
  /// `what` (a column name), when it is empty or not a finite number.
  double number(std::size_t i, std::string_view what) const;
  /// The same, but an empty cell is NaN.
  double number_or_nan(std::size_t i, std::string_view what) const;

  /// Throws InputError "name:line:col: message"; col is the 1-based field
  /// number, 0 to leave it out.
  [[noreturn]] void fail(std::size_t col, const std::string& message) const;

  /// 1-based number of the current line in the file (0 before the first).
  std::size_t line() const { return line_no_; }
  const std::string& name() const { return name_; }
  /// The text not read yet.
  std::string_view rest() const {
    return pos_ >= text_.size() ? std::string_view() : text_.substr(pos_);
  }
  /// Lines not read yet (an upper bound of the rows to come, for reserving).
  std::size_t lines_left() const {
    if (pos_ >= text_.size()) return 0;
    const std::string_view rest = text_.substr(pos_);
    return static_cast<std::size_t>(std::count(rest.begin(), rest.end(), '\n')) + 1;
  }

 private:
  bool next_line();
  void split();

  std::string_view text_;
  std::string name_;
  char delimiter_;
  std::size_t pos_ = 0, line_no_ = 0;
  std::string_view line_;
  std::vector<std::string_view> cells_;  // grows to the widest line, never shrinks
  std::size_t count_ = 0;                // cells of the current line
};

// ---------------------------------------------------------------------------

namespace detail {
/// from_chars reported out of range: overflow (not finite) or underflow (ok).
NumberParse out_of_range(const char* b, const char* e, double& value);
inline bool is_blank(char c) {
  return c == ' ' || c == '\t';
}
inline std::string_view trim(std::string_view s) {
  while (!s.empty() && is_blank(s.front()))
    s.remove_prefix(1);
  while (!s.empty() && is_blank(s.back()))
    s.remove_suffix(1);
  return s;
}
}  // namespace detail

// Inline, as the rest of the row loop: the inner loop of every reader.
inline bool CsvReader::next_line() {
  while (pos_ < text_.size()) {
    std::size_t end = text_.find('\n', pos_);
    if (end == std::string_view::npos) end = text_.size();
    line_ = text_.substr(pos_, end - pos_);
    if (!line_.empty() && line_.back() == '\r') line_.remove_suffix(1);
    pos_ = end + 1;
    ++line_no_;
    std::size_t i = 0;
    while (i < line_.size() && detail::is_blank(line_[i]))
      ++i;
    if (i < line_.size() && line_[i] != '#') return true;  // not blank, not a comment
  }
  return false;
}

inline void CsvReader::split() {
  // The hot loop of every reader: no allocation once the vector is as wide
  // as the widest line.
  count_ = 0;
  const char* data = line_.data();
  const std::size_t size = line_.size();
  if (delimiter_ == ' ') {
    for (std::size_t i = 0; i < size;) {
      while (i < size && detail::is_blank(data[i]))
        ++i;
      const std::size_t start = i;
      while (i < size && !detail::is_blank(data[i]))
        ++i;
      if (i == start) break;
      if (count_ == cells_.size()) cells_.emplace_back();
      cells_[count_++] = line_.substr(start, i - start);
    }
    return;
  }
  std::size_t start = 0;
  while (true) {
    std::size_t end = start;
    while (end < size && data[end] != delimiter_)
      ++end;
    if (count_ == cells_.size()) cells_.emplace_back();
    cells_[count_++] = detail::trim(line_.substr(start, end - start));
    if (end == size) break;
    start = end + 1;
  }
}

inline bool CsvReader::next() {
  if (!next_line()) {
    count_ = 0;
    return false;
  }
  split();
  return true;
}

// Inline: it is the inner loop of every reader (a call cost a tenth of a parse).
inline NumberParse parse_number(std::string_view cell, double& value) {
  const char* b = cell.data();
  const char* e = b + cell.size();
  // from_chars does not take a leading '+'; users do write it.
  if (e - b > 1 && *b == '+' && b[1] != '+' && b[1] != '-') ++b;
  const auto [p, ec] = std::from_chars(b, e, value);
  if (ec == std::errc() && p == e)
    return std::isfinite(value) ? NumberParse::Ok : NumberParse::NotFinite;
  if (ec == std::errc::result_out_of_range && p == e) return detail::out_of_range(b, e, value);
  return NumberParse::Malformed;
}

}  // namespace tsp
