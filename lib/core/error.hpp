#pragma once
// Errors by layer: the library throws these for bad input; the apps catch
// them and print what() as one line. Programmer errors are asserts.

#include <cstddef>
#include <stdexcept>
#include <string>

namespace tsp {

/// Bad input: a file that cannot be read, or content that breaks the data
/// contract. what() is one line, "FILE:LINE:COL: what was expected", with the
/// line and column left out where they do not apply (line and col are 1-based,
/// 0 means "not applicable").
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, std::size_t line, std::size_t col, const std::string& message)
      : std::runtime_error(format(file, line, col, message)),
        file_(std::move(file)),
        line_(line),
        col_(col) {}

  const std::string& file() const { return file_; }
  std::size_t line() const { return line_; }
  std::size_t col() const { return col_; }

 private:
  static std::string format(const std::string& file, std::size_t line, std::size_t col,
                            const std::string& message) {
    // Appends, not operator+ chains: g++ 12 warns falsely (-Wrestrict) on those.
    std::string s;
    s.reserve(file.size() + message.size() + 32);
    s.append(file);
    if (line > 0) s.append(":").append(std::to_string(line));
    if (line > 0 && col > 0) s.append(":").append(std::to_string(col));
    s.append(": ").append(message);
    return s;
  }
  std::string file_;
  std::size_t line_;
  std::size_t col_;
};

/// An output that cannot be written (folder not writable, output equal to an
/// input, disk full). Nothing partial is left behind when this is thrown.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A setting out of its valid range, named by its config key.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace tsp
