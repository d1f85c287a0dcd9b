#pragma once
// What every fuzz target shares: the input as text, the readers' documented
// errors as a normal outcome, a broken promise as a crash, and a scratch
// folder of the process's own.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "core/error.hpp"

namespace tsp::fuzz {

inline std::string_view text_of(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

/// Runs `read`; an InputError is what a reader says of bad input, so it is
/// no finding. Any other exception escapes, terminates, and libFuzzer
/// reports it with the input.
template <typename Read>
void allow_input_errors(Read&& read) {
  try {
    read();
  } catch (const InputError&) {
  }
}

/// A promise of the reader's documentation broken by an input it accepted.
[[noreturn]] inline void broken(const char* what) {
  std::fprintf(stderr, "fuzz: accepted input breaks its promise: %s\n", what);
  std::abort();
}
inline void expect(bool promise, const char* what) {
  if (!promise) broken(what);
}

/// A folder for this process's files, removed at exit (one per fuzzing
/// worker: parallel jobs do not share it).
inline const std::filesystem::path& scratch_dir() {
  static const std::filesystem::path dir = [] {
    std::filesystem::path d =
        std::filesystem::temp_directory_path() / ("tsp-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  static const struct Remover {
    ~Remover() {
      std::error_code ignored;
      std::filesystem::remove_all(dir, ignored);
    }
  } remover;
  return dir;
}

inline void write_file(const std::filesystem::path& path, std::string_view bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), std::streamsize(bytes.size()));
  if (!out) broken("cannot write the scratch file");
}

}  // namespace tsp::fuzz
