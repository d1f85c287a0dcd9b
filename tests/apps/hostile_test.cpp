// The hostile-input corpus (tests/hostile/, README "Hardening"): every case
// of every folder's cases.tsv runs the built tool on its input and checks
// exactly what the manifest states: the exit code, stderr's one line (file,
// where, what was expected) or the accepted result's stated property, no
// crash text, and for a refused input nothing written: the working folder
// is byte for byte what it was before the run (a planted previous output
// left as it was, no temporary left over).
//
// cases.tsv, one case a line, fields separated by tabs ('#' lines are
// comments):
//   NAME  PREPARE  COMMAND  EXIT  EXPECT
// PREPARE is '-' or steps separated by " ; " that make inputs the folder
// does not commit (too big, or made by a tool):
//   rows FILE N DT [gap=G@K]   a circle log of N rows DT apart (+G s from row K on)
//   long-line FILE BYTES [HEADER]  a CSV whose second line has a pn cell of BYTES digits
//   long-value FILE KEY BYTES  a config whose KEY has a value of BYTES digits
//   head SRC DST BYTES         the first BYTES bytes of SRC (@/ is the source tree)
//   copy SRC DST | rm PATH | mkdir PATH
//   write PATH TEXT            TEXT with \n, \t, \r, \0 escapes
//   replace PATH OLD NEW       every OLD in PATH replaced
//   run TOOL ARGS...           a tool run that must succeed (a run folder, a planted output)
// COMMAND is the tool and its arguments, split at spaces. EXPECT is
//   = LINE       stderr is exactly this one line
//   ~ REGEX      stderr is one line matching REGEX (ECMAScript, whole line)
//   ok PROPS...  accepted; each PROP is rows:FILE=N (data rows of a CSV in
//                out/), json:FILE:a.b.c=V (or <V, >V for numbers), or
//                stderr~REGEX (each stderr line must match one; without it
//                stderr must be empty).

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "../support/test_paths.hpp"
#include "../support/tool_runner.hpp"

namespace fs = std::filesystem;

namespace {

using tsp::testing::Scratch;
using tsp::testing::slurp;
using tsp::testing::spit;
using tsp::testing::ToolResult;

const fs::path kCorpus = fs::path(TSP_SOURCE_DIR) / "tests" / "hostile";

std::string tool_path(const std::string& tool) {
  return std::string(TSP_BINARY_DIR) + "/apps/" + tool + "/" + tool;
}

std::vector<std::string> split(const std::string& s, const std::string& sep) {
  std::vector<std::string> out;
  std::size_t pos = 0;
  while (true) {
    const std::size_t end = s.find(sep, pos);
    out.push_back(s.substr(pos, end == std::string::npos ? std::string::npos : end - pos));
    if (end == std::string::npos) return out;
    pos = end + sep.size();
  }
}

std::vector<std::string> words(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  for (std::string w; in >> w;)
    out.push_back(w);
  return out;
}

std::string unescape(const std::string& s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] != '\\' || i + 1 == s.size()) {
      out += s[i];
      continue;
    }
    const char c = s[++i];
    out += c == 'n'   ? '\n'
           : c == 't' ? '\t'
           : c == 'r' ? '\r'
           : c == '0' ? '\0'
           : c == 's' ? ' '
                      : c;
  }
  return out;
}

struct Case {
  std::string folder, name, prepare, command, expect;
  int exit = 0;
};

std::vector<Case> load_cases() {
  std::vector<Case> cases;
  std::vector<fs::path> folders;
  for (const auto& e : fs::directory_iterator(kCorpus))
    if (e.is_directory() && fs::exists(e.path() / "cases.tsv")) folders.push_back(e.path());
  std::sort(folders.begin(), folders.end());
  for (const fs::path& folder : folders) {
    std::istringstream in(slurp(folder / "cases.tsv"));
    for (std::string line; std::getline(in, line);) {
      if (line.empty() || line[0] == '#') continue;
      const std::vector<std::string> f = split(line, "\t");
      Case c;
      c.folder = folder.filename().string();
      if (f.size() != 5) {
        c.name = "malformed_manifest_line";
        c.expect = "manifest line has " + std::to_string(f.size()) + " fields: " + line;
        c.exit = -999;
      } else {
        c.name = f[0];
        c.prepare = f[1];
        c.command = f[2];
        c.exit = std::stoi(f[3]);
        c.expect = f[4];
      }
      cases.push_back(c);
    }
  }
  return cases;
}

// ------------------------------------------------------------ inputs made at run time

fs::path source_or_work(const std::string& p, const fs::path& work) {
  return p.rfind("@/", 0) == 0 ? fs::path(TSP_SOURCE_DIR) / p.substr(2) : work / p;
}

// A circle of 10 m radius, 0.05 rad a row, with a deterministic 0.1 m wobble
// standing in for noise (so that the noise estimate has something to see).
void write_rows(const fs::path& file, long n, double dt, double gap, long gap_at) {
  std::ofstream out(file, std::ios::binary);
  out << "t,pe,pn\n";
  char buf[96];
  for (long k = 0; k < n; ++k) {
    const double a = 0.05 * double(k), t = double(k) * dt + (k >= gap_at ? gap : 0.0);
    const double wobble = 0.1 * std::sin(7.3 * double(k)) * std::cos(3.1 * double(k));
    const int len = std::snprintf(buf, sizeof buf, "%.3f,%.4f,%.4f\n", t, 10 * std::cos(a) + wobble,
                                  10 * std::sin(a) - wobble);
    out.write(buf, len);
  }
}

std::string prepare(const Case& c, const Scratch& s) {
  if (c.prepare == "-") return {};
  for (const std::string& step : split(c.prepare, " ; ")) {
    const std::vector<std::string> w = words(step);
    if (w.empty()) continue;
    const std::string& verb = w[0];
    const auto at = [&](std::size_t i) { return i < w.size() ? w[i] : std::string(); };
    if (verb == "rows") {
      double gap = 0;
      long gap_at = std::stol(at(2));
      if (w.size() > 4 && at(4).rfind("gap=", 0) == 0) {
        const std::vector<std::string> g = split(at(4).substr(4), "@");
        gap = std::stod(g[0]);
        gap_at = std::stol(g[1]);
      }
      write_rows(s.work() / at(1), std::stol(at(2)), std::stod(at(3)), gap, gap_at);
    } else if (verb == "long-line") {
      // HEADER (default t,pe,pn): its other cells 0 after t, pe, pn.
      const std::string header = w.size() > 3 ? at(3) : "t,pe,pn";
      std::string rest;
      for (std::size_t n = std::count(header.begin(), header.end(), ','); n > 2; --n)
        rest += ",0";
      const std::string digits(std::stoul(at(2)), '1');
      spit(s.work() / at(1), header + "\n0.0,1.0," + digits + rest + "\n0.1,1.1,2.1" + rest +
                                 "\n0.2,1.2,2.2" + rest + "\n");
    } else if (verb == "long-value") {
      spit(s.work() / at(1), at(2) + " = " + std::string(std::stoul(at(3)), '1') + "\n");
    } else if (verb == "head") {
      spit(s.work() / at(2), slurp(source_or_work(at(1), s.work())).substr(0, std::stoul(at(3))));
    } else if (verb == "copy") {
      fs::copy(source_or_work(at(1), s.work()), s.work() / at(2), fs::copy_options::recursive);
    } else if (verb == "rm") {
      fs::remove_all(s.work() / at(1));
    } else if (verb == "mkdir") {
      fs::create_directories(s.work() / at(1));
    } else if (verb == "write") {
      const std::size_t from = step.find(w[1]) + w[1].size() + 1;
      spit(s.work() / at(1), unescape(from < step.size() ? step.substr(from) : std::string()));
    } else if (verb == "replace") {
      std::string text = slurp(s.work() / at(1));
      const std::string from = unescape(at(2)), to = unescape(at(3));
      std::size_t n = 0;
      for (std::size_t p = text.find(from); p != std::string::npos;
           p = text.find(from, p + to.size()), ++n)
        text.replace(p, from.size(), to);
      if (n == 0) return "replace: '" + at(2) + "' is not in " + at(1);
      spit(s.work() / at(1), text);
    } else if (verb == "run") {
      const ToolResult r = s.run(tool_path(at(1)), {w.begin() + 2, w.end()});
      if (r.code != 0) return "prepare step '" + step + "' failed: " + r.err;
    } else {
      return "unknown prepare step '" + step + "'";
    }
  }
  return {};
}

// ------------------------------------------------------------ checks

// Every file under `dir` with its bytes, by path relative to it.
std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string rel = fs::relative(e.path(), dir).string();
    files[rel] = e.is_directory() ? std::string("<dir>") : slurp(e.path());
  }
  return files;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);)
    out.push_back(l);
  return out;
}

// Text a crash, a sanitizer or an uncaught exception leaves on stderr.
bool looks_like_a_crash(const std::string& err) {
  for (const char* s :
       {"Traceback", "AddressSanitizer", "runtime error:", "terminate called", "Aborted",
        "Segmentation", "std::", "Assertion", "what():", "[mjpeg @", "OpenCV(", "[ERROR:"})
    if (err.find(s) != std::string::npos) return true;
  return false;
}

// Data rows of a CSV: lines that are not empty, not the header, not comments.
long data_rows(const std::string& text) {
  long n = 0;
  bool header = true;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    if (end > pos && text[pos] != '#') {
      if (header)
        header = false;
      else
        ++n;
    }
    pos = end + 1;
  }
  return n;
}

// A cell that is not a finite number: nan, inf (any case), as the writers
// would print them. The files hold no word with these letters in a row.
bool has_non_finite(const std::string& text) {
  for (const char* word : {"nan", "NaN", "NAN", "inf", "Inf", "INF"})
    if (text.find(word) != std::string::npos) return true;
  return false;
}

void check_property(const std::string& prop, const fs::path& out) {
  if (prop.rfind("rows:", 0) == 0) {
    const std::size_t eq = prop.find('=');
    const fs::path file = out / prop.substr(5, eq - 5);
    ASSERT_TRUE(fs::exists(file)) << file;
    EXPECT_EQ(data_rows(slurp(file)), std::stol(prop.substr(eq + 1))) << prop;
  } else if (prop.rfind("json:", 0) == 0) {
    const std::size_t op = prop.find_first_of("=<>", 5);
    const std::vector<std::string> where = split(prop.substr(5, op - 5), ":");
    ASSERT_EQ(where.size(), 2u) << prop;
    const nlohmann::json all = nlohmann::json::parse(slurp(out / where[0]));
    const nlohmann::json* v = &all;
    for (const std::string& key : split(where[1], ".")) {
      ASSERT_TRUE(v->is_object() && v->contains(key)) << prop << ": no " << key;
      v = &(*v)[key];
    }
    const std::string want = prop.substr(op + 1);
    if (prop[op] == '=') {
      if (v->is_number())
        EXPECT_DOUBLE_EQ(v->get<double>(), std::stod(want)) << prop;
      else if (v->is_string())
        EXPECT_EQ(v->get<std::string>(), want) << prop;
      else
        EXPECT_EQ(v->dump(), want) << prop;
    } else {
      ASSERT_TRUE(v->is_number()) << prop << ": " << v->dump();
      const double got = v->get<double>(), bound = std::stod(want);
      if (prop[op] == '<')
        EXPECT_LT(got, bound) << prop;
      else
        EXPECT_GT(got, bound) << prop;
    }
  } else if (prop.rfind("stderr~", 0) != 0) {
    ADD_FAILURE() << "unknown property '" << prop << "'";
  }
}

class Hostile : public ::testing::TestWithParam<Case> {};

TEST_P(Hostile, GivesTheStatedOutcome) {
  const Case& c = GetParam();
  ASSERT_NE(c.exit, -999) << c.expect;
  Scratch s("tsp-hostile");
  for (const auto& e : fs::directory_iterator(kCorpus / c.folder))
    if (e.path().filename() != "cases.tsv")
      fs::copy(e.path(), s.work() / e.path().filename(), fs::copy_options::recursive);
  const std::string prepared = prepare(c, s);
  ASSERT_TRUE(prepared.empty()) << prepared;
  const auto before = snapshot(s.work());

  std::vector<std::string> args = words(c.command);
  ASSERT_FALSE(args.empty());
  const std::string tool = tool_path(args[0]);
  args.erase(args.begin());
  const ToolResult r = s.run(tool, args);

  EXPECT_EQ(r.code, c.exit) << r;
  EXPECT_FALSE(looks_like_a_crash(r.err)) << r;
  EXPECT_TRUE(r.err.empty() || r.err.back() == '\n') << r;
  const std::vector<std::string> err = lines_of(r.err);
  const fs::path out = s.work() / "out";

  if (c.expect.rfind("ok", 0) == 0) {
    const std::vector<std::string> props = words(c.expect.substr(2));
    std::vector<std::regex> allowed;
    for (const std::string& p : props)
      if (p.rfind("stderr~", 0) == 0) allowed.emplace_back(p.substr(7));  // \s for a blank
    for (const std::string& line : err)
      EXPECT_TRUE(std::any_of(allowed.begin(), allowed.end(),
                              [&](const std::regex& re) { return std::regex_match(line, re); }))
          << "unexpected stderr line: " << line;
    ASSERT_TRUE(fs::is_directory(out)) << r;
    for (const std::string& p : props)
      check_property(p, out);
    // Accepted: every number written is finite.
    for (const auto& e : fs::recursive_directory_iterator(out)) {
      if (e.path().extension() == ".csv") {
        EXPECT_FALSE(has_non_finite(slurp(e.path()))) << e.path();
      }
    }
    return;
  }

  ASSERT_EQ(err.size(), 1u) << "expected one line on stderr\n" << r;
  if (c.expect.rfind("= ", 0) == 0)
    EXPECT_EQ(err[0], c.expect.substr(2));
  else if (c.expect.rfind("~ ", 0) == 0)
    EXPECT_TRUE(std::regex_match(err[0], std::regex(c.expect.substr(2))))
        << err[0] << "\n  does not match\n"
        << c.expect.substr(2);
  else
    ADD_FAILURE() << "EXPECT is neither '= LINE', '~ REGEX' nor 'ok ...': " << c.expect
                  << "\nSTDERR " << err[0];
  // Refused: nothing written, nothing left over, a previous output as it was.
  const auto after = snapshot(s.work());
  for (const auto& [path, bytes] : after)
    EXPECT_TRUE(before.count(path)) << "left behind: " << path;
  for (const auto& [path, bytes] : before) {
    const auto it = after.find(path);
    EXPECT_TRUE(it != after.end() && it->second == bytes) << "changed or removed: " << path;
  }
}

// The case by its name in a failure, not as bytes.
void PrintTo(const Case& c, std::ostream* os) {
  *os << c.folder << "/" << c.name;
}

std::string case_name(const ::testing::TestParamInfo<Case>& info) {
  std::string n = info.param.folder + "_" + info.param.name;
  for (char& ch : n)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return n;
}

INSTANTIATE_TEST_SUITE_P(Corpus, Hostile, ::testing::ValuesIn(load_cases()), case_name);

}  // namespace
