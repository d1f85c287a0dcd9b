#include "io/csv_reader.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "core/error.hpp"

namespace tsp {

namespace {

// Long cells are cut so that a message stays one readable line.
std::string quoted(std::string_view s) {
  constexpr std::size_t kMax = 40;
  std::string q = "'";
  q.append(s.substr(0, kMax));
  if (s.size() > kMax) q.append("...");
  return q.append("'");
}

}  // namespace

NumberParse detail::out_of_range(const char* b, const char* e, double& value) {
  // from_chars flags overflow and underflow alike; strtod tells them apart.
  const std::string copy(b, e);
  value = std::strtod(copy.c_str(), nullptr);
  return std::isfinite(value) ? NumberParse::Ok : NumberParse::NotFinite;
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
