#pragma once
// The whole text of one of tsp-ingest's small input files (a pose log, a
// timestamp file), to parse with CsvReader:
//
//   const std::string text = read_input_text("own.csv");   // InputError "own.csv: cannot be read"
//   CsvReader csv(text, "own.csv");
//
// Keep the string alive while the reader runs: its cells point into it.

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "core/error.hpp"
#include "io/atomic_output.hpp"

namespace tsp::vision {

inline std::string read_input_text(const std::filesystem::path& path) {
  complete_interrupted_commits(path);
  std::ifstream in(path, std::ios::binary);
  if (!std::filesystem::is_regular_file(path) || !in)
    throw InputError(path.string(), 0, 0, "cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace tsp::vision
