#pragma once
// A CSV read back by the tests with code of their own, never with the
// library that wrote it: '#' comments and blank lines skipped, the first
// other line the header.

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

namespace tsp::testing {

/// The cells of one line; a trailing separator gives a last empty cell.
inline std::vector<std::string> split(std::string_view line, char sep = ',') {
  std::vector<std::string> cells;
  std::size_t start = 0;
  while (true) {
    const std::size_t end = line.find(sep, start);
    cells.emplace_back(line.substr(start, end == std::string_view::npos ? end : end - start));
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
  return cells;
}

/// Not blank and not a comment (possibly indented).
inline bool is_data_line(std::string_view line) {
  const std::size_t i = line.find_first_not_of(" \t");
  return i != std::string_view::npos && line[i] != '#';
}

/// The lines of `text`, without line ends ("\n" or "\r\n").
inline std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(line);
  }
  return lines;
}

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;

  std::size_t col(const std::string& name) const {
    const auto it = std::find(header.begin(), header.end(), name);
    EXPECT_NE(it, header.end()) << "no column " << name;
    return it == header.end() ? 0 : static_cast<std::size_t>(it - header.begin());
  }
  std::vector<std::string> column(const std::string& name) const {
    const std::size_t c = col(name);
    std::vector<std::string> v;
    for (const auto& r : rows)
      v.push_back(c < r.size() ? r[c] : std::string());
    return v;
  }
  std::string cell(std::size_t row, const std::string& name) const {
    return rows.at(row).at(col(name));
  }
  /// The cell as a number; an empty cell is NaN.
  double num(std::size_t row, const std::string& name) const {
    const std::string s = cell(row, name);
    return s.empty() ? std::numeric_limits<double>::quiet_NaN() : std::stod(s);
  }
};

inline Csv parse_csv(const std::string& text) {
  Csv csv;
  bool header = true;
  for (const std::string& line : lines_of(text)) {
    if (!is_data_line(line)) continue;
    if (header)
      csv.header = split(line);
    else
      csv.rows.push_back(split(line));
    header = false;
  }
  return csv;
}

}  // namespace tsp::testing
