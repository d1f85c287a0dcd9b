#include "io/csv_reader.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "core/error.hpp"
#include "core/printable.hpp"

namespace tsp {

namespace {

// Long cells are cut so that a message stays one readable line.
std::string quoted(std::string_view s) {
  return quoted_excerpt(s);  // a NUL or a line end in it written \xNN
}

}  // namespace

NumberParse detail::out_of_range(const char* b, const char* e, double& value) {
  // from_chars flags overflow and underflow alike; strtod tells them apart.
  const std::string copy(b, e);
  value = std::strtod(copy.c_str(), nullptr);
  return std::isfinite(value) ? NumberParse::Ok : NumberParse::NotFinite;
}

char detect_delimiter(std::string_view text) {
  CsvReader lines(text, "", '\n');  // '\n' never splits a line: each line is one cell
  if (!lines.next()) return ',';
  const std::string_view header = lines.line_text();
  std::vector<std::string_view> rows;
  while (rows.size() < 5 && lines.next())
    rows.push_back(lines.line_text());
  char best = 0, most = 0;
  std::ptrdiff_t best_count = 0, most_count = 0;
  for (char d : {',', '\t', ';'}) {
    const std::ptrdiff_t n = std::count(header.begin(), header.end(), d);
    if (n > most_count) most = d, most_count = n;
    if (n <= best_count) continue;
    if (std::all_of(rows.begin(), rows.end(),
                    [&](std::string_view r) { return std::count(r.begin(), r.end(), d) == n; }))
      best = d, best_count = n;
  }
  if (best) return best;
  // Rows that disagree with the header: its delimiter, for the reader's error on the row.
  if (most) return most;
  CsvReader words(header, "", ' ');
  return words.next() && words.size() >= 2 ? ' ' : ',';
}

char delimiter_char(std::string_view name) {
  if (name == "auto") return 0;
  if (name == "comma") return ',';
  if (name == "tab") return '\t';
  if (name == "semicolon") return ';';
  if (name == "space") return ' ';
  throw ConfigError("delimiter: expected one of auto, comma, tab, semicolon, space, got '" +
                    std::string(name) + "'");
}

const char* delimiter_name(char delimiter) {
  switch (delimiter) {
    case ',':
      return "comma";
    case '\t':
      return "tab";
    case ';':
      return "semicolon";
    case ' ':
      return "space";
    default:
      return "auto";
  }
}

CsvReader::CsvReader(std::string_view text, std::string name, char delimiter)
    : text_(text), name_(std::move(name)), delimiter_(delimiter) {
  if (text_.starts_with("\xEF\xBB\xBF")) text_.remove_prefix(3);
}

std::vector<std::string_view> CsvReader::read_header(std::string_view what) {
  if (!next()) throw InputError(name_, 0, 0, std::string("empty file; expected ").append(what));
  return {cells_.begin(), cells_.begin() + static_cast<std::ptrdiff_t>(count_)};
}

double CsvReader::number(std::size_t i, std::string_view what) const {
  double v = 0.0;
  const std::string_view s = cell(i);
  if (parse_number(s, v) == NumberParse::Ok) return v;
  fail(i + 1,
       std::string("expected a number for ").append(what).append(", got ").append(quoted(s)));
}

double CsvReader::number_or_nan(std::size_t i, std::string_view what) const {
  if (cell(i).empty()) return std::nan("");
  return number(i, what);
}

void CsvReader::fail(std::size_t col, const std::string& message) const {
  throw InputError(name_, line_no_, col, message);
}

}  // namespace tsp
