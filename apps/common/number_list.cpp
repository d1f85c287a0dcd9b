#include "number_list.hpp"

#include <algorithm>
#include <cmath>
#include <exception>

#include "core/error.hpp"

namespace tsp::cli {

std::vector<double> number_list(const std::string& option, const std::string& text, std::size_t n) {
  std::vector<double> v;
  std::size_t pos = 0;
  while (pos <= text.size()) {  // an empty last cell ("1,2,") is a cell, and not a number
    const std::size_t end = std::min(text.find(',', pos), text.size());
    const std::string cell = text.substr(pos, end - pos);
    std::size_t used = 0;
    double x = 0;
    try {
      x = std::stod(cell, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    while (used < cell.size() && cell[used] == ' ')
      ++used;
    if (used == 0 || used != cell.size() || !std::isfinite(x))
      throw ConfigError(option + ": '" + cell + "' is not a number");
    v.push_back(x);
    pos = end + 1;
  }
  if (v.size() != n)
    throw ConfigError(option + ": expected " + std::to_string(n) +
                      " comma-separated numbers, got '" + text + "'");
  return v;
}

}  // namespace tsp::cli
