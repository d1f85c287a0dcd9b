#include "io/csv_writer.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstring>
#include <iterator>
#include <limits>

#include "core/memory.hpp"

namespace tsp {

namespace {
constexpr std::int64_t kPow10[] = {1,      10,      100,      1000,      10000,
                                   100000, 1000000, 10000000, 100000000, 1000000000};

// "00" "01" ... "99", for fixed()'s digits two at a time.
constexpr auto kDigitPairs = [] {
  std::array<char, 200> pairs{};
  for (int i = 0; i < 100; ++i) {
    pairs[2 * i] = static_cast<char>('0' + i / 10);
    pairs[2 * i + 1] = static_cast<char>('0' + i % 10);
  }
  return pairs;
}();

// 10^0 .. 10^19, and how many digits `u` has (whole parts are mostly of
// a few, and alike from row to row: the loop's branch is predicted).
constexpr auto kPowers = [] {
  std::array<std::uint64_t, 20> p{};
  p[0] = 1;
  for (std::size_t i = 1; i < p.size(); ++i)
    p[i] = 10 * p[i - 1];
  return p;
}();
std::size_t whole_digits(std::uint64_t u) {
  std::size_t d = 1;
  while (d < kPowers.size() && u >= kPowers[d])
    ++d;
  return d;
}

// The digits of `u` ending just before `end`; returns where they begin.
char* write_whole(char* end, std::uint64_t u) {
  char* p = end;
  while (u >= 100) {
    p -= 2;
    std::memcpy(p, &kDigitPairs[2 * (u % 100)], 2);
    u /= 100;
  }
  if (u >= 10) {
    p -= 2;
    std::memcpy(p, &kDigitPairs[2 * u], 2);
  } else {
    *--p = static_cast<char>('0' + u);
  }
  return p;
}

// Shortest round-trip form at `out` (room for 32); returns its length.
std::size_t write_exact(char* out, double value) {
  return static_cast<std::size_t>(std::to_chars(out, out + 32, value).ptr - out);
}
}  // namespace

CsvWriter::CsvWriter(std::size_t bytes) {
  grow(bytes);
}

void CsvWriter::grow(std::size_t bytes) {
  const std::size_t old = buf_.size();
  const std::size_t size = std::max(2 * old, used_ + bytes + 2 * kRoom);
  // The new room faulted in at once, on huge pages where the kernel allows
  // (core/memory.hpp), before resize() writes its zeros: page by page, a
  // 140 MB table took 35,000 faults.
  buf_.reserve(size);
  prepare_to_fill(buf_.data() + old, size - old);
  buf_.resize(size);
}

void CsvWriter::comment(std::string_view text) {
  put("# ", 2);
  put(text.data(), text.size());
  put("\n", 1);
  row_started_ = false;
}

void CsvWriter::header(std::string_view comma_separated_names) {
  put(comma_separated_names.data(), comma_separated_names.size());
  put("\n", 1);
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
    wrote(write_exact(room(), value));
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
  // Straight into the room past the text, from the right: the length first.
  // (Built in a scratch buffer and copied, the copy stalled on the stores
  // it read back: a fifth of the time of a field.)
  const auto u = static_cast<std::uint64_t>(n);
  // The whole and the fractional part apart, two digits a division each:
  // two short chains of dependent divisions side by side. Six decimals,
  // nearly every field, divide by a constant.
  const std::uint64_t whole = decimals == 6 ? u / 1000000 : u / kPow10[decimals];
  auto frac = static_cast<std::uint32_t>(u - whole * kPow10[decimals]);
  const bool negative = std::signbit(value);  // printf keeps "-0.00"
  const std::size_t size = (negative ? 1 : 0) + whole_digits(whole) +
                           (decimals > 0 ? static_cast<std::size_t>(decimals) + 1 : 0);
  char* const out = room();
  char* p = out + size;
  int left = decimals;
  for (; left >= 2; left -= 2) {
    p -= 2;
    std::memcpy(p, &kDigitPairs[2 * (frac % 100)], 2);
    frac /= 100;
  }
  if (left == 1) *--p = static_cast<char>('0' + frac);
  if (decimals > 0) *--p = '.';
  write_whole(p, whole);
  if (negative) *out = '-';
  wrote(size);
}

void CsvWriter::exact(double value) {
  separator();
  if (std::isnan(value)) return;
  wrote(write_exact(room(), value));
}

void CsvWriter::recurring(double value) {
  for (std::size_t i = 0; i < remembered_count_; ++i)
    // Bitwise, not ==: 0.0 and -0.0 read the same but are written apart.
    if (std::memcmp(&remembered_[i].value, &value, sizeof value) == 0) {
      separator();
      put(remembered_[i].text, remembered_[i].size);
      return;
    }
  if (std::isnan(value) || remembered_count_ == std::size(remembered_)) {
    exact(value);
    return;
  }
  Remembered& r = remembered_[remembered_count_++];
  r.value = value;
  r.size = static_cast<unsigned char>(write_exact(r.text, value));
  separator();
  put(r.text, r.size);
}

void CsvWriter::integer(std::int64_t value) {
  separator();
  wrote(static_cast<std::size_t>(std::to_chars(room(), room() + 32, value).ptr - room()));
}

void CsvWriter::text(std::string_view value) {
  separator();
  put(value.data(), value.size());
}

void CsvWriter::end_row() {
  ensure_room();
  *room() = '\n';
  wrote(1);
  row_started_ = false;
}

}  // namespace tsp
