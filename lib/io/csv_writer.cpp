#include "io/csv_writer.hpp"

#include <charconv>
#include <cmath>
#include <limits>

namespace tsp {

namespace {
constexpr std::int64_t kPow10[] = {1,      10,      100,      1000,      10000,
                                   100000, 1000000, 10000000, 100000000, 1000000000};

void append_exact(std::string& buf, double value) {
  char tmp[32];
  auto res = std::to_chars(tmp, tmp + sizeof tmp, value);
  buf.append(tmp, res.ptr);
}
}  // namespace

void CsvWriter::comment(std::string_view text) {
  buf_ += "# ";
  buf_ += text;
  buf_.push_back('\n');
  row_started_ = false;
}

void CsvWriter::header(std::string_view comma_separated_names) {
  buf_ += comma_separated_names;
  buf_.push_back('\n');
  row_started_ = false;
}

void CsvWriter::fixed(double value, int decimals) {
  separator();
  if (std::isnan(value)) return;
  if (decimals < 0) decimals = 0;
  if (decimals > 9) decimals = 9;
  const double scale = static_cast<double>(kPow10[decimals]);
  const double magnitude = std::fabs(value);
  const double scaled = magnitude * scale;
  // Beyond 2^53 the integer path would lose digits: use the exact form.
  if (!(scaled < 9.0e15)) {
    append_exact(buf_, value);
    return;
  }
  const double below = std::floor(scaled);
  const double past_half = (scaled - below) - 0.5;  // exact whenever it is near 0
  std::int64_t n = static_cast<std::int64_t>(below);
  if (scaled < 1e9 && std::fabs(past_half) > 1e-6) {
    // Clear of a tie by far more than the product's rounding (< 1.2e-7 here).
    if (past_half > 0.0) ++n;
  } else {
    // Round the exact product magnitude * 10^decimals the way printf does
    // (half to even on exact ties). `scaled` is that product already rounded
    // once, so rounding it again goes wrong near ties (0.277201645 with 8
    // decimals): fma recovers what the multiplication lost.
    const double lost = std::fma(magnitude, scale, -scaled);
    if (past_half > 0.0 || (past_half == 0.0 && (lost > 0.0 || (lost == 0.0 && (n & 1))))) ++n;
    // From 2^52 on `scaled` is a whole number and the product may sit half-way.
    if (std::fabs(lost) == 0.5 && (n & 1)) n += lost > 0.0 ? 1 : -1;
  }
  // Digits from the right into a small buffer, then one append.
  char tmp[32];
  char* end = tmp + sizeof tmp;
  char* p = end;
  std::uint64_t u = static_cast<std::uint64_t>(n);
  for (int i = 0; i < decimals; ++i) {
    *--p = static_cast<char>('0' + u % 10);
    u /= 10;
  }
  if (decimals > 0) *--p = '.';
  do {
    *--p = static_cast<char>('0' + u % 10);
    u /= 10;
  } while (u != 0);
  // printf keeps the sign of a negative value that rounds to zero ("-0.00").
  if (std::signbit(value)) *--p = '-';
  buf_.append(p, static_cast<std::size_t>(end - p));
}

void CsvWriter::exact(double value) {
  separator();
  if (std::isnan(value)) return;
  append_exact(buf_, value);
}

void CsvWriter::integer(std::int64_t value) {
  separator();
  char tmp[24];
  auto res = std::to_chars(tmp, tmp + sizeof tmp, value);
  buf_.append(tmp, res.ptr);
}

void CsvWriter::text(std::string_view value) {
  separator();
  buf_ += value;
}

void CsvWriter::end_row() {
  buf_.push_back('\n');
  row_started_ = false;
}

}  // namespace tsp
