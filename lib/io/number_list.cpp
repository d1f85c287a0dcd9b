#include "io/number_list.hpp"

#include <algorithm>
#include <string_view>

#include "core/error.hpp"
#include "core/printable.hpp"
#include "io/csv_reader.hpp"

namespace tsp {

std::vector<double> number_list(const std::string& option, const std::string& text, std::size_t n) {
  std::vector<double> v;
  std::size_t pos = 0;
  while (pos <= text.size()) {  // an empty last cell ("1,2,") is a cell, and not a number
    const std::size_t end = std::min(text.find(',', pos), text.size());
    const std::string cell = text.substr(pos, end - pos);
    // Blanks around a number are allowed ("0, -60, 1.5"), as in a CSV cell.
    std::string_view number = cell;
    number.remove_prefix(std::min(number.find_first_not_of(" \t"), number.size()));
    number.remove_suffix(number.size() - (number.find_last_not_of(" \t") + 1));
    double x = 0;
    if (tsp::parse_number(number, x) != NumberParse::Ok)
      throw ConfigError(option + ": " + quoted_excerpt(cell) + " is not a number");
    v.push_back(x);
    pos = end + 1;
  }
  if (v.size() != n)
    throw ConfigError(option + ": expected " + std::to_string(n) +
                      " comma-separated numbers, got " + quoted_excerpt(text));
  return v;
}

}  // namespace tsp
