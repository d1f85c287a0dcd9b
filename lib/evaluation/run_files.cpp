#include "evaluation/run_files.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>
#include <sstream>
#include <string_view>

#include "core/error.hpp"
#include "io/atomic_output.hpp"
#include "io/position_log_reader.hpp"

namespace tsp::eval {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<std::string_view> split(std::string_view line, char sep) {
  std::vector<std::string_view> cells;
  std::size_t start = 0;
  while (true) {
    const std::size_t end = line.find(sep, start);
    cells.push_back(line.substr(start, end == std::string_view::npos ? end : end - start));
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
  return cells;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t'))
    s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

// A CSV read line by line: '#' comments and blank lines skipped, the first
// other line the header. Cells are looked up by column name.
class Table {
 public:
  Table(const std::string& text, std::string name) : name_(std::move(name)), in_(text) {
    std::string_view line;
    while (next_line(line)) {
      for (std::string_view h : split(line, ','))
        header_.emplace_back(trim(h));
      return;
    }
    throw InputError(name_, 0, 0, "empty file, expected a header row");
  }

  // Index of column `name`; throws when a required one is missing.
  int column(std::string_view col, bool required = true) const {
    const auto it = std::find(header_.begin(), header_.end(), col);
    if (it != header_.end()) return static_cast<int>(it - header_.begin());
    if (required)
      throw InputError(name_, header_line_, 0,
                       "no column '" + std::string(col) + "' (not a tsp-filter output?)");
    return -1;
  }

  bool next_row() {
    std::string_view line;
    if (!next_line(line)) return false;
    cells_ = split(line, ',');
    if (cells_.size() != header_.size())
      throw InputError(name_, line_no_, 0,
                       "expected " + std::to_string(header_.size()) + " fields, found " +
                           std::to_string(cells_.size()));
    return true;
  }

  std::string_view text(int c) const {
    return c < 0 ? std::string_view() : trim(cells_[static_cast<std::size_t>(c)]);
  }

  // A number; an empty cell (or a column the file lacks) is NaN.
  double number(int c) const {
    const std::string_view s = text(c);
    if (s.empty()) return kNaN;
    double v = 0;
    const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || p != s.data() + s.size() || !std::isfinite(v))
      throw InputError(name_, line_no_, position_of(c),
                       "expected a number, found '" + std::string(s) + "'");
    return v;
  }

  double required_number(int c) const {
    const double v = number(c);
    if (std::isnan(v)) throw InputError(name_, line_no_, position_of(c), "expected a number");
    return v;
  }

  [[noreturn]] void fail(int c, const std::string& message) const {
    throw InputError(name_, line_no_, position_of(c), message);
  }

 private:
  bool next_line(std::string_view& out) {
    while (std::getline(in_, line_)) {
      ++line_no_;
      const std::string_view t = trim(line_);
      if (t.empty() || t.front() == '#') continue;
      if (header_.empty()) header_line_ = line_no_;
      out = line_;
      if (!out.empty() && out.back() == '\r') out.remove_suffix(1);
      return true;
    }
    return false;
  }
  // 1-based column (character) where cell c starts.
  std::size_t position_of(int c) const {
    std::size_t pos = 1;
    for (int i = 0; i < c; ++i)
      pos += cells_[static_cast<std::size_t>(i)].size() + 1;
    return pos;
  }

  std::string name_;
  std::istringstream in_;
  std::string line_;
  std::size_t line_no_ = 0, header_line_ = 0;
  std::vector<std::string> header_;
  std::vector<std::string_view> cells_;
};

bool known_status(std::string_view s) {
  return s == "updated" || s == "predicted" || s == "gated" || s == "reset" || s == "lost";
}

}  // namespace

std::vector<TrackRow> parse_track_csv(const std::string& text, const std::string& name) {
  Table csv(text, name);
  const int t = csv.column("t"), pe = csv.column("pe"), pn = csv.column("pn");
  const int pee = csv.column("p_ee"), pen = csv.column("p_en"), pnn = csv.column("p_nn");
  const int status = csv.column("status"), reset = csv.column("reset", false);
  const int ie = csv.column("innov_e", false), in = csv.column("innov_n", false);
  const int nis = csv.column("nis", false);
  std::vector<TrackRow> rows;
  while (csv.next_row()) {
    TrackRow r;
    r.t = csv.required_number(t);
    if (!rows.empty() && r.t <= rows.back().t) csv.fail(t, "time does not increase");
    r.status = csv.text(status);
    if (!known_status(r.status))
      csv.fail(status, "expected a status (updated, predicted, gated, reset, lost), found '" +
                           r.status + "'");
    r.reset = csv.text(reset);
    r.x = {csv.number(pe), csv.number(pn)};
    r.P << csv.number(pee), csv.number(pen), csv.number(pen), csv.number(pnn);
    r.innovation = {csv.number(ie), csv.number(in)};
    r.nis = csv.number(nis);
    rows.push_back(std::move(r));
  }
  if (rows.empty()) throw InputError(name, 0, 0, "a header without rows");
  return rows;
}

std::vector<PredictionRow> parse_predictions_csv(const std::string& text, const std::string& name) {
  Table csv(text, name);
  const int t = csv.column("t"), h = csv.column("horizon");
  const int pe = csv.column("pe"), pn = csv.column("pn");
  std::vector<PredictionRow> rows;
  while (csv.next_row()) {
    PredictionRow r;
    r.t = csv.required_number(t);
    r.horizon = csv.required_number(h);
    r.x = {csv.required_number(pe), csv.required_number(pn)};
    rows.push_back(r);
  }
  return rows;  // a run too short to predict has none: not an error
}

RunFiles read_run_folder(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  const std::string name = dir.string();
  if (!fs::is_directory(dir))
    throw InputError(name, 0, 0, "not a folder (expected a tsp-filter output)");
  for (const char* f : {"track.csv", "predictions.csv", "summary.json"})
    if (!fs::is_regular_file(dir / f))
      throw InputError(name, 0, 0, std::string("not a tsp-filter output folder (no ") + f + ")");
  RunFiles run;
  run.dir = dir;
  run.track = parse_track_csv(read_file(dir / "track.csv"), (dir / "track.csv").string());
  run.predictions =
      parse_predictions_csv(read_file(dir / "predictions.csv"), (dir / "predictions.csv").string());
  return run;
}

namespace {

// TUM: "t x y z qx qy qz qw" per line. Only t, x, y are used (east, north).
bool looks_like_tum(const std::string& text) {
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    const std::string_view t = trim(line);
    if (t.empty() || t.front() == '#') continue;
    if (t.find(',') != std::string_view::npos) return false;
    std::istringstream fields{std::string(t)};
    int n = 0;
    for (double v; fields >> v;)
      ++n;
    return n == 8 && fields.eof();
  }
  return false;
}

TimedPath parse_tum(const std::string& text, const std::string& name) {
  TimedPath path;
  std::istringstream in(text);
  std::size_t line_no = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    const std::string_view t = trim(line);
    if (t.empty() || t.front() == '#') continue;
    std::istringstream fields{std::string(t)};
    double v[8];
    int n = 0;
    while (n < 8 && fields >> v[n])
      ++n;
    std::string rest;
    if (n != 8 || (fields >> rest))
      throw InputError(name, line_no, 0, "expected 8 numbers (TUM: t x y z qx qy qz qw)");
    if (!path.t.empty() && v[0] <= path.t.back())
      throw InputError(name, line_no, 1, "time does not increase");
    path.t.push_back(v[0]);
    path.p.emplace_back(v[1], v[2]);
  }
  return path;
}

// A "# units: ..." or "# frame: ..." comment that names other units or
// another frame than the contract's is refused: metres against feet, or ENU
// against NED, would give errors that look like a bad filter.
void check_stated_units(const std::string& text, const std::string& name) {
  std::istringstream in(text);
  std::size_t line_no = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    const std::string_view t = trim(line);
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

TimedPath read_truth_file(const std::string& path) {
  const std::string text = read_file(path);
  check_stated_units(text, path);
  if (looks_like_tum(text)) return parse_tum(text, path);
  const PositionLog log = parse_position_log(text, path);
  TimedPath truth;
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
