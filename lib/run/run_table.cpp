#include "run/run_table.hpp"

#include <algorithm>

#include "core/error.hpp"

namespace tsp::detail {

std::size_t RunTable::column(std::string_view col, bool required) const {
  const auto it = std::find(header_.begin(), header_.end(), col);
  if (it != header_.end()) return static_cast<std::size_t>(it - header_.begin());
  if (required)
    throw InputError(csv_.name(), header_line_, 0,
                     std::string("no column '").append(col).append("' (not a tsp-filter output?)"));
  return kAbsent;
}

bool RunTable::next() {
  if (!csv_.next()) return false;
  if (csv_.size() != header_.size())
    csv_.fail(0, "expected " + std::to_string(header_.size()) + " fields, found " +
                     std::to_string(csv_.size()));
  return true;
}

}  // namespace tsp::detail
