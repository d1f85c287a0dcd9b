#include "evaluation/truth_file.hpp"

#include <cctype>

#include "core/error.hpp"
#include "io/log_formats.hpp"
#include "io/read_file.hpp"

namespace tsp::eval {

namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t'))
    s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

// A "# units: ..." or "# frame: ..." comment that names other units or
// another frame than the contract's is refused: metres against feet, or ENU
// against NED, would give errors that look like a bad filter.
void check_stated_units(std::string_view text, const std::string& name) {
  std::size_t pos = 0, line_no = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view t = trim(text.substr(pos, end - pos));
    pos = end + 1;
    ++line_no;
    if (t.empty()) continue;
    if (t.front() != '#') break;  // only the comments above the data
    std::string body(trim(t.substr(1)));
    for (char& c : body)
      c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    for (const auto& [key, expected] :
         {std::pair{"units:", "s,m,localenu"}, std::pair{"frame:", "localenu"}}) {
      if (body.rfind(key, 0) != 0) continue;
      std::string value;
      for (char c : body.substr(std::string_view(key).size()))
        if (c != ' ' && c != '\t') value += c;
      if (value != expected)
        throw InputError(name, line_no, 0,
                         "states " + std::string(trim(t.substr(1))) +
                             "; expected seconds, metres, local east-north-up (" +
                             (std::string_view(key) == "units:" ? "units: s, m, local ENU"
                                                                : "frame: local ENU") +
                             "); convert the file first");
    }
  }
}

}  // namespace

TimedPath read_truth_file(const std::string& path, const LogReadOptions& reading) {
  const std::string text = read_file(path);
  check_stated_units(text, path);
  const PositionLog log = parse_log(text, path, reading);
  TimedPath truth;
  truth.geodetic = !log.geodetic_origin.empty();
  for (std::size_t i = 0; i < log.rows.size(); ++i) {
    const Vec2 p = log.has_truth() ? log.truth[i] : log.rows[i].z;
    const bool present = log.has_truth() ? p.allFinite() : log.rows[i].has_position;
    if (!present) continue;
    truth.t.push_back(log.rows[i].t);
    truth.p.push_back(p);
  }
  return truth;
}

}  // namespace tsp::eval
