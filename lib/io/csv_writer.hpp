#pragma once
// A CSV writer that formats numbers without locale or iostream overhead:
// tsp-filter writes tens of millions of fields, and printf-style formatting
// was the bottleneck of a whole run.

#include <cstdint>
#include <string>
#include <string_view>

namespace tsp {

/// Builds CSV text in memory; the caller writes the buffer out (see
/// OutputSet). Fields are separated by commas, rows end in '\n'. A NaN is
/// written as an empty field, which the log reader reads back as "absent".
class CsvWriter {
 public:
  /// Reserve room for about `bytes` of text up front.
  explicit CsvWriter(std::size_t bytes = 0) { buf_.reserve(bytes); }

  /// `# text` on a line of its own (metadata; readers skip it).
  void comment(std::string_view text);
  /// A header row from comma-joined names.
  void header(std::string_view comma_separated_names);

  /// Fixed-point with `decimals` digits after the point (0..9); values too
  /// large for that fall back to shortest round-trip form.
  void fixed(double value, int decimals);
  /// Shortest form that reads back to the same double.
  void exact(double value);
  void integer(std::int64_t value);
  void text(std::string_view value);
  void end_row();

  const std::string& str() const { return buf_; }
  std::string& str() { return buf_; }
  std::size_t size() const { return buf_.size(); }
  void clear() {
    buf_.clear();
    row_started_ = false;
  }

 private:
  void separator() {
    if (row_started_) buf_.push_back(',');
    row_started_ = true;
  }
  std::string buf_;
  bool row_started_ = false;
};

}  // namespace tsp
