#pragma once
// Reading an input file whole, with the one error every reader gives for a
// file that is not there or not a file.

#include <filesystem>
#include <string>

namespace tsp {

/// The whole content of `path`; throws InputError naming it when it is
/// missing, a folder, or cannot be read.
std::string read_file(const std::filesystem::path& path);

}  // namespace tsp
