#pragma once
// A CSV of the run folder read by column name (internal to lib/run): the
// header names the columns, every row must have as many fields.

#include <cstddef>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "io/csv_reader.hpp"

namespace tsp::detail {

class RunTable {
 public:
  RunTable(std::string_view text, const std::string& name) : csv_(text, name) {
    header_ = csv_.read_header("a header row");
    header_line_ = csv_.line();
  }
  static constexpr std::size_t kAbsent = static_cast<std::size_t>(-1);

  /// Index of column `col`; kAbsent when it is optional and missing.
  std::size_t column(std::string_view col, bool required = true) const;
  /// The next row; false at the end. Throws on a row with the wrong count.
  bool next();
  std::string_view text(std::size_t c) const {
    return c == kAbsent ? std::string_view() : csv_.cell(c);
  }
  /// A number; an empty cell, or a column the file lacks, is NaN.
  double number(std::size_t c) const {
    return c == kAbsent ? std::numeric_limits<double>::quiet_NaN()
                        : csv_.number_or_nan(c, header_[c]);
  }
  double required_number(std::size_t c) const { return csv_.number(c, header_[c]); }
  [[noreturn]] void fail(std::size_t c, const std::string& message) const {
    csv_.fail(c == kAbsent ? 0 : c + 1, message);
  }

 private:
  CsvReader csv_;
  std::vector<std::string_view> header_;
  std::size_t header_line_ = 0;
};

}  // namespace tsp::detail
