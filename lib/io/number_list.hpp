#pragma once
// Settings that take a few numbers in one value, as tsp-ingest's and
// tsp-simulate's options do ("0,-60,1.5,90,9.5,0": a camera pose).
//
//   const std::vector<double> p = number_list("camera-pose", "0,-60,1.5,90,9.5,0", 6);
//
// The common mistake is a count that does not match: "1,2" for three
// numbers is refused with the count, never padded.

#include <cstddef>
#include <string>
#include <vector>

namespace tsp {

/// "a,b,c" -> exactly n finite numbers in the number grammar of every tsp
/// input (tsp::parse_number; blanks around each allowed), or a ConfigError
/// naming `option` and the cell that is not a number.
std::vector<double> number_list(const std::string& option, const std::string& text, std::size_t n);

}  // namespace tsp
