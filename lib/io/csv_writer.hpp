#pragma once
// A CSV writer that formats numbers without locale or iostream overhead:
// tsp-filter writes tens of millions of fields, and printf-style formatting
// was the bottleneck of a whole run.

#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

namespace tsp {

/// Builds CSV text in memory; the caller writes the buffer out (see
/// OutputSet). Fields are separated by commas, rows end in '\n'. A NaN is
/// written as an empty field, which the log reader reads back as "absent".
class CsvWriter {
 public:
  /// Reserve room for about `bytes` of text up front.
  explicit CsvWriter(std::size_t bytes = 0);

  /// `# text` on a line of its own (metadata; readers skip it).
  void comment(std::string_view text);
  /// A header row from comma-joined names.
  void header(std::string_view comma_separated_names);

  /// Fixed-point with `decimals` digits after the point (0..9); values too
  /// large for that fall back to shortest round-trip form.
  void fixed(double value, int decimals);
  /// Shortest form that reads back to the same double.
  void exact(double value);
  /// exact() for a value that comes back row after row (a horizon): its
  /// text is remembered, as shortest round-trip formatting costs ~800
  /// instructions a number.
  void recurring(double value);
  void integer(std::int64_t value);
  void text(std::string_view value);
  void end_row();

  /// The text so far.
  std::string_view view() const { return {buf_.data(), used_}; }
  /// The text so far as a string of its own (its spare room given up).
  std::string& str() {
    buf_.resize(used_);
    return buf_;
  }
  std::size_t size() const { return used_; }
  void clear() {
    used_ = 0;
    row_started_ = false;
  }

 private:
  // Numbers are written straight into the buffer, which has this much room
  // past the text before every field (a std::string's append was a third
  // of the cost of a field).
  static constexpr std::size_t kRoom = 64;
  char* room() { return buf_.data() + used_; }
  void grow(std::size_t bytes);
  void put(const char* p, std::size_t n) {
    if (buf_.size() - used_ < n + kRoom) grow(n);
    std::memcpy(room(), p, n);
    used_ += n;
  }
  /// Room for a field (str() gave it up).
  void ensure_room() {
    if (buf_.size() - used_ < kRoom) grow(0);
  }
  void separator() {
    ensure_room();
    if (row_started_) *room() = ',', ++used_;
    row_started_ = true;
  }
  /// After writing a field of `n` bytes at room().
  void wrote(std::size_t n) { used_ += n; }
  std::string buf_;  // the text is its first used_ bytes
  std::size_t used_ = 0;
  bool row_started_ = false;
  struct Remembered {
    double value;
    unsigned char size;
    char text[32];
  };
  Remembered remembered_[8];
  std::size_t remembered_count_ = 0;
};

}  // namespace tsp
