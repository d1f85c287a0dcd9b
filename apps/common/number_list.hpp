#pragma once
// Options that take a few numbers in one value ("0,-60,1.5,90,9.5,0").

#include <cstddef>
#include <string>
#include <vector>

namespace tsp::cli {

/// "a,b,c" -> exactly n finite numbers in the number grammar of every tsp
/// input (tsp::parse_number; blanks around each allowed), or a ConfigError
/// naming `option` and the cell that is not a number.
std::vector<double> number_list(const std::string& option, const std::string& text, std::size_t n);

}  // namespace tsp::cli
