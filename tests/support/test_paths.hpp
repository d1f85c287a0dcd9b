#pragma once
// Where the tests find the build, the checkout and the shared real flights,
// found at run time from the test program's own path rather than compiled
// in: compiled-in paths differ from clone to clone, and would make ccache
// miss every test source in a fresh clone (CI's).
//
//   const std::string kFilter = std::string(TSP_BINARY_DIR) + "/apps/tsp-filter/tsp-filter";

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

namespace tsp::testing {

/// The build folder: the nearest folder above the running program that
/// holds a CMakeCache.txt.
inline const std::string& binary_dir() {
  static const std::string dir = [] {
    namespace fs = std::filesystem;
    for (fs::path p = fs::read_symlink("/proc/self/exe").parent_path(); !p.empty();
         p = p.parent_path()) {
      if (fs::exists(p / "CMakeCache.txt")) return p.string();
      if (p == p.root_path()) break;
    }
    throw std::runtime_error("test_paths.hpp: no CMakeCache.txt above the test program");
  }();
  return dir;
}

/// The checkout the build was configured from (CMakeCache.txt's
/// CMAKE_HOME_DIRECTORY).
inline const std::string& source_dir() {
  static const std::string dir = [] {
    std::ifstream cache(binary_dir() + "/CMakeCache.txt");
    const std::string key = "CMAKE_HOME_DIRECTORY:INTERNAL=";
    for (std::string line; std::getline(cache, line);)
      if (line.rfind(key, 0) == 0) return line.substr(key.size());
    throw std::runtime_error("test_paths.hpp: no CMAKE_HOME_DIRECTORY in CMakeCache.txt");
  }();
  return dir;
}

/// Real flight data recorded by others, beside the checkout, not in it;
/// tests that need it skip when it is absent.
inline const std::string& real_data_dir() {
  static const std::string dir = source_dir() + "/../shared/data/real";
  return dir;
}

}  // namespace tsp::testing

#define TSP_BINARY_DIR (::tsp::testing::binary_dir().c_str())
#define TSP_SOURCE_DIR (::tsp::testing::source_dir().c_str())
#define TSP_REAL_DATA_DIR (::tsp::testing::real_data_dir().c_str())
