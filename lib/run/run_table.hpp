#pragma once
// A CSV of the run folder read by column name (internal to lib/run): the
// header names the columns, every row must have as many fields. Read from
// text in memory, or from a file a chunk at a time (a 1 M row run's files
// are 480 MB of text: held whole, they were most of tsp-report's memory).

#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "io/csv_reader.hpp"

namespace tsp::detail {

class RunTable {
 public:
  /// The table in `text`, which must outlive the reader.
  RunTable(std::string_view text, const std::string& name);
  /// The table in `file`, read `chunk` bytes at a time (at least; a longer
  /// line is read whole). Throws InputError as read_file() does for a file
  /// that is missing, a folder or unreadable.
  explicit RunTable(const std::filesystem::path& file, std::size_t chunk = kChunk);
  ~RunTable();
  RunTable(const RunTable&) = delete;
  RunTable& operator=(const RunTable&) = delete;

  static constexpr std::size_t kAbsent = static_cast<std::size_t>(-1);
  static constexpr std::size_t kChunk = std::size_t{4} << 20;

  /// Index of column `col`; kAbsent when it is optional and missing.
  std::size_t column(std::string_view col, bool required = true) const;
  /// The next row; false at the end. Throws on a row with the wrong count.
  bool next();
  /// About how many rows are left (from the bytes left and the lines read
  /// so far), for reserving: a guess, never a limit.
  std::size_t rows_hint() const;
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
  void read_header();
  /// The next line of the text, past chunk ends; false at the end.
  bool next_line();
  /// Reads the next chunk (whole lines) into the reader; false at the end of the file.
  bool refill();

  std::string name_;
  CsvReader csv_;
  std::vector<std::string> header_names_;  // owned: the chunk they were read from goes
  std::vector<std::string_view> header_;
  std::size_t header_line_ = 0;
  // Reading a file: its chunks in buf_, the part of a line past the last
  // chunk's end kept for the next.
  std::FILE* file_ = nullptr;
  std::size_t chunk_ = 0, file_size_ = 0, consumed_ = 0, piece_size_ = 0;
  std::string buf_;
  std::size_t carry_ = 0;
  bool at_end_ = true;
};

}  // namespace tsp::detail
