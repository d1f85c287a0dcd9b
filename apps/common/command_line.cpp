#include "command_line.hpp"

namespace tsp::cli {

std::string command_line(const std::string& name, int argc, char** argv) {
  std::string cmd = name;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const bool plain = !arg.empty() && arg.find_first_not_of(
                                           "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                           "0123456789-_.,/=:+@%") == std::string::npos;
    cmd += ' ';
    if (plain) {
      cmd += arg;
    } else {
      cmd += '\'';
      for (char c : arg)
        cmd += (c == '\'') ? std::string("'\\''") : std::string(1, c);
      cmd += '\'';
    }
  }
  return cmd;
}

}  // namespace tsp::cli
