#pragma once
// The invocation of a tool as one line that a POSIX shell reads back as
// the same words, for the files that record how they were made.
//
//   command_line("tsp-simulate", argc, argv)   // tsp-simulate --seed 3 -o 'my log.csv'
//
// Words of plain characters (letters, digits, -_.,/=:+@%) stand as they
// are; any other word is single-quoted, a quote in it written '\''.

#include <string>

namespace tsp::cli {

/// `name` (for argv[0], so that the line does not depend on the path the
/// tool was run by) and argv[1..argc), each word quoted where needed.
std::string command_line(const std::string& name, int argc, char** argv);

}  // namespace tsp::cli
