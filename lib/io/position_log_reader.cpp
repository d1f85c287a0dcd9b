#include "io/position_log_reader.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <exception>
#include <limits>
#include <string>
#include <thread>

#include "core/error.hpp"
#include "core/memory.hpp"
#include "core/printable.hpp"
#include "io/csv_reader.hpp"
#include "io/limits.hpp"
#include "io/read_file.hpp"

namespace tsp {

namespace {

// The contract's fields, in the order rows are assembled.
enum Field : int {
  kT,
  kPe,
  kPn,
  kPu,
  kSpeed,
  kSigma,
  kRee,
  kRen,
  kRnn,
  kTruthPe,
  kTruthPn,
  kLat,  // lat, lon, alt: the position in degrees instead of pe, pn, pu
  kLon,
  kAlt,
  kNumFields
};
constexpr int kSkip = -1;  // a header column that feeds no field

struct FieldNames {
  std::string_view name;
  std::array<std::string_view, 2> aliases;  // empty entries are unused
};
constexpr std::array<FieldNames, kNumFields> kNames{{
    {"t", {"time", "timestamp"}},
    {"pe", {"x", "east"}},
    {"pn", {"y", "north"}},
    {"pu", {"z", "up"}},
    {"speed", {}},
    {"sigma", {}},
    {"r_ee", {}},
    {"r_en", {}},
    {"r_nn", {}},
    {"truth_pe", {}},
    {"truth_pn", {}},
    {"lat", {"latitude"}},
    {"lon", {"longitude"}},
    {"alt", {"altitude"}},
}};

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool is_blank(char c) {
  return c == ' ' || c == '\t';
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_blank(s.front()))
    s.remove_prefix(1);
  while (!s.empty() && is_blank(s.back()))
    s.remove_suffix(1);
  return s;
}

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    auto lower = [](char c) { return (c >= 'A' && c <= 'Z') ? static_cast<char>(c + 32) : c; };
    if (lower(a[i]) != lower(b[i])) return false;
  }
  return true;
}

// Messages are built by appending pieces: cheaper than operator+ chains, and
// GCC 12 warns falsely (-Wrestrict, PR105329) on `"literal" + std::string`.
void append(std::string& s, std::string_view piece) {
  s += piece;
}
void append(std::string& s, std::size_t n) {
  char tmp[24];
  s.append(tmp, std::to_chars(tmp, tmp + sizeof tmp, n).ptr);
}
template <typename... Pieces>
std::string cat(const Pieces&... pieces) {
  std::string s;
  (append(s, pieces), ...);
  return s;
}

std::string quoted(std::string_view s) {
  // Long cells are cut, and a NUL or a line end written \xNN, so the
  // message stays one readable line.
  return quoted_excerpt(s);
}

std::string field_list_with_aliases(Field f) {
  std::string s;
  for (auto a : kNames[f].aliases) {
    if (a.empty()) continue;
    s += s.empty() ? "" : ", ";
    s += a;
  }
  return s;
}

// What the header says: which field each column feeds, and where each field is.
struct Header {
  std::vector<int> role;                      // per column: Field or kSkip
  std::array<std::size_t, kNumFields> col{};  // 1-based column of each field; 0 = absent
  std::array<std::string_view, kNumFields> as_written{};  // header name of each field
  bool has(Field f) const { return col[f] != 0; }
};

// Where the rows before left off: the time each row must exceed.
struct PreviousRow {
  std::size_t line = 0;  // 0: none yet
  double t = 0.0;
  std::string_view t_text;
};

class Parser {
 public:
  Parser(std::string_view text, const std::string& name, const ColumnMap& map, char delimiter)
      : csv_(text, name, delimiter), delimiter_(delimiter), name_(name), map_(map) {}
  /// The rows of a piece of the file `lines_before` lines in, with the
  /// header `head` read.
  Parser(const Parser& head, std::string_view piece, std::size_t lines_before)
      : csv_(piece, head.name_, head.delimiter_, lines_before),
        delimiter_(head.delimiter_),
        name_(head.name_),
        map_(head.map_),
        header_(head.header_) {}

  PositionLog parse();
  std::size_t time_column() const { return header_.col[kT]; }

 private:
  bool geodetic() const { return header_.has(kLat) || header_.has(kLon) || header_.has(kAlt); }
  /// The columns of the position: lon, lat or pe, pn.
  Field east() const { return geodetic() ? kLon : kPe; }
  Field north() const { return geodetic() ? kLat : kPn; }
  const std::string& mapped(Field f) const {
    switch (f) {
      case kT:
        return map_.t;
      case kPe:
        return map_.pe;
      case kPn:
        return map_.pn;
      case kPu:
        return map_.pu;
      case kSpeed:
        return map_.speed;
      case kSigma:
        return map_.sigma;
      case kRee:
        return map_.r_ee;
      case kRen:
        return map_.r_en;
      case kRnn:
        return map_.r_nn;
      case kTruthPe:
        return map_.truth_pe;
      case kTruthPn:
        return map_.truth_pn;
      case kLat:
        return map_.lat;
      case kLon:
        return map_.lon;
      case kAlt:
        return map_.alt;
      default:
        return map_.t;
    }
  }

  /// The rows of the text left, appended to `log`, each after `prev`.
  void parse_rows(PositionLog& log, PreviousRow& prev);
  PositionLog empty_log() const;
  void reserve(PositionLog& log, std::size_t lines) const;

  int role_of(std::string_view col_name, std::size_t col);
  void read_header();
  void check_header_complete(std::string_view line);

  // Row cells, trimmed, per field (empty when absent or blank).
  using Cells = std::array<std::string_view, kNumFields>;
  void split_row(Cells& cells) const;
  double number(const Cells& cells, Field f) const {
    // Hot path: the one number grammar; the rest is for errors.
    double v = 0.0;
    const NumberParse r = parse_number(cells[f], v);
    if (r == NumberParse::Ok) return v;
    number_error(cells[f], f, r);
  }
  [[noreturn]] void number_error(std::string_view s, Field f, NumberParse r) const;
  /// A length in metres: a number within kMaxMetres, so that its square
  /// and differences stay finite (1e308 would make the filter's inf).
  double metres(const Cells& cells, Field f) const {
    const double v = number(cells, f);
    if (!(std::abs(v) <= kMaxMetres))  // the message only when it fails: per row
      fail(header_.col[f], cat(quoted(cells[f]), " in column ", column_label(f),
                               " is beyond 1e9 m; expected metres in a local frame (a latitude "
                               "and longitude log: name its columns lat, lon)"));
    return v;
  }
  /// A row's (lon, lat) within their ranges.
  void check_degrees(const Vec2& lon_lat) const {
    if (!(std::abs(lon_lat.y()) <= kMaxLatitude))  // the message only when it fails: per row
      fail(header_.col[kLat],
           cat(latitude_problem(lon_lat.y()), " in column ", column_label(kLat)));
    if (!(lon_lat.x() >= kMinLongitude && lon_lat.x() <= kMaxLongitude))
      fail(header_.col[kLon],
           cat(longitude_problem(lon_lat.x()), " in column ", column_label(kLon)));
  }

  [[noreturn]] void fail(std::size_t col, const std::string& message) const {
    csv_.fail(col, message);
  }
  std::string column_label(Field f) const {
    std::string s = quoted(header_.as_written[f]);
    if (!iequals(header_.as_written[f], kNames[f].name)) s += cat(" (", kNames[f].name, ")");
    return s;
  }

  CsvReader csv_;
  char delimiter_;
  const std::string& name_;
  const ColumnMap& map_;
  Header header_;
};

int Parser::role_of(std::string_view col_name, std::size_t col) {
  // A name the user mapped wins over the ignore list and the defaults.
  int explicit_field = kSkip;
  for (int f = 0; f < kNumFields; ++f) {
    const std::string& m = mapped(static_cast<Field>(f));
    if (m.empty() || !iequals(trim(m), col_name)) continue;
    if (explicit_field != kSkip)
      fail(col, cat("column ", quoted(col_name), " (column ", col, ") is mapped to both ",
                    kNames[explicit_field].name, " and ", kNames[f].name,
                    "; map each field to its own column"));
    explicit_field = f;
  }
  if (explicit_field != kSkip) return explicit_field;

  for (const auto& ign : map_.ignore)
    if (iequals(trim(ign), col_name)) return kSkip;

  // A mapped field no longer answers to its default names.
  for (int f = 0; f < kNumFields; ++f) {
    if (!mapped(static_cast<Field>(f)).empty()) continue;
    if (iequals(col_name, kNames[f].name)) return f;
    for (auto a : kNames[f].aliases)
      if (!a.empty() && iequals(col_name, a)) return f;
  }

  if (map_.ignore_unknown) return kSkip;
  if (col_name.empty())
    fail(col, cat("empty column name (column ", col,
                  "); name every column of the header, or skip it with --ignore-column ''"));
  fail(col,
       cat("unknown column ", quoted(col_name), " (column ", col,
           "); expected one of t, pe, pn, pu, speed, sigma, r_ee, r_en, r_nn, truth_pe, "
           "truth_pn, lat, lon, alt or their aliases; map it with --col-<field> or skip it with "
           "--ignore-column"));
}

void Parser::read_header() {
  const std::vector<std::string_view> names = csv_.read_header("a header row with t,pe,pn");
  for (std::size_t col = 1; col <= names.size(); ++col) {
    std::string_view col_name = names[col - 1];
    // "t": quotes are how spreadsheets write names; the name is inside.
    if (col_name.size() >= 2 && col_name.front() == '"' && col_name.back() == '"')
      col_name = trim(col_name.substr(1, col_name.size() - 2));
    const int f = role_of(col_name, col);
    header_.role.push_back(f);
    if (f != kSkip) {
      if (header_.has(static_cast<Field>(f)))
        fail(col, cat("duplicate column: ", quoted(header_.as_written[f]), " (column ",
                      header_.col[f], ") and ", quoted(col_name), " (column ", col, ") both give ",
                      kNames[f].name, "; keep one, or skip the other with --ignore-column"));
      header_.col[f] = col;
      header_.as_written[f] = col_name;
    }
  }
  check_header_complete(csv_.line_text());
}

void Parser::check_header_complete(std::string_view line) {
  // One family gives the position: metres or degrees, never both.
  const auto first_of = [&](std::initializer_list<Field> fs) {
    for (Field f : fs)
      if (header_.has(f)) return f;
    return kNumFields;
  };
  const Field metres = first_of({kPe, kPn, kPu}), degrees = first_of({kLat, kLon, kAlt});
  if (metres != kNumFields && degrees != kNumFields) {
    const Field later = header_.col[metres] > header_.col[degrees] ? metres : degrees;
    fail(header_.col[later],
         cat(quoted(header_.as_written[metres]), " (column ", header_.col[metres], ") and ",
             quoted(header_.as_written[degrees]), " (column ", header_.col[degrees],
             ") both give the position, in metres and in degrees; keep one family (pe,pn[,pu] or "
             "lat,lon[,alt]), skip the other with --ignore-column"));
  }
  for (Field f : {kT, east(), north()}) {
    if (header_.has(f)) continue;
    const std::string& m = mapped(f);
    const std::string what =
        m.empty() ? cat(quoted(kNames[f].name), " (or ", field_list_with_aliases(f), ")")
                  : cat(quoted(trim(m)), " (mapped to ", kNames[f].name, ")");
    fail(0, cat("missing column ", what, "; header is: ", trim(line)));
  }
  const int n_r = header_.has(kRee) + header_.has(kRen) + header_.has(kRnn);
  if (n_r != 0 && n_r != 3) {
    std::string found, missing;
    for (Field f : {kRee, kRen, kRnn}) {
      std::string& s = header_.has(f) ? found : missing;
      if (!s.empty()) s += ", ";
      s += kNames[f].name;
    }
    fail(0, cat("columns r_ee, r_en, r_nn go together; found ", found, " but not ", missing));
  }
  if (header_.has(kSigma) && n_r == 3)
    fail(header_.col[kSigma],
         cat("both sigma (column ", header_.col[kSigma],
             ") and r_ee,r_en,r_nn give the measurement noise, which is ambiguous; keep one, "
             "skip the other with --ignore-column"));
  if (header_.has(kTruthPe) != header_.has(kTruthPn)) {
    const Field have = header_.has(kTruthPe) ? kTruthPe : kTruthPn;
    const Field lack = have == kTruthPe ? kTruthPn : kTruthPe;
    fail(header_.col[have], cat(kNames[have].name, " (column ", header_.col[have], ") needs ",
                                kNames[lack].name, " too; give both truth columns or neither"));
  }
}

void Parser::split_row(Cells& cells) const {
  const std::size_t expected = header_.role.size();
  if (csv_.size() != expected) fail(0, cat("expected ", expected, " fields, found ", csv_.size()));
  for (std::size_t c = 0; c < expected; ++c)
    if (const int f = header_.role[c]; f != kSkip) cells[f] = csv_.cell(c);
}

void Parser::number_error(std::string_view s, Field f, NumberParse r) const {
  const std::size_t col = header_.col[f];
  if (r == NumberParse::Malformed)
    fail(col, cat("malformed number ", quoted(s), " in column ", column_label(f),
                  "; expected a decimal number"));
  fail(col, cat(quoted(s), " in column ", column_label(f),
                " is not a finite number; expected a decimal number"));
}

// A body this large is read in two halves at once, on two threads: reading
// was a fifth of a 1 M row run, on one core while the other waited.
constexpr std::size_t kParallelBytes = 4u << 20;

void Parser::reserve(PositionLog& log, std::size_t lines) const {
  // One row per line at most: reserved once, no growth copies, and faulted
  // in at once (core/memory.hpp).
  const auto room = [&](auto& v) {
    v.reserve(lines);
    prepare_to_fill(v.data(), v.capacity() * sizeof(v[0]));
  };
  room(log.rows);
  room(log.line);
  if (header_.has(kTruthPe)) room(log.truth);
  if (header_.has(kPu) || header_.has(kAlt)) room(log.up);
}

PositionLog Parser::empty_log() const {
  PositionLog log;
  log.path = name_;
  log.has_speed = header_.has(kSpeed);
  log.has_noise = header_.has(kSigma) || header_.has(kRee);
  return log;
}

PositionLog Parser::parse() {
  read_header();
  const std::size_t header_line = csv_.line();
  PositionLog log = empty_log();
  PreviousRow prev;
  const std::string_view body = csv_.rest();
  // The second half from a line start near the middle.
  const std::size_t mid =
      body.size() >= kParallelBytes ? body.find('\n', body.size() / 2) : body.npos;
  if (mid == body.npos || mid + 1 >= body.size()) {
    parse_rows(log, prev);
  } else {
    const std::string_view first = body.substr(0, mid + 1), second = body.substr(mid + 1);
    const std::size_t lines_before =
        header_line + static_cast<std::size_t>(std::count(first.begin(), first.end(), '\n'));
    Parser head(*this, first, header_line), tail(*this, second, lines_before);
    // Room for both halves, so that joining them copies the second once.
    reserve(log, lines_before - header_line + tail.csv_.lines_left());
    PositionLog later = empty_log();
    PreviousRow tail_prev;
    std::exception_ptr tail_error;
    std::thread reader([&] {
      try {
        tail.parse_rows(later, tail_prev);
      } catch (...) {
        tail_error = std::current_exception();
      }
    });
    try {
      head.parse_rows(log, prev);
    } catch (...) {
      reader.join();
      throw;  // the first half's error: the first in the file
    }
    reader.join();
    if (tail_error || (!later.rows.empty() && prev.line != 0 && !(later.rows.front().t > prev.t))) {
      // An error in the second half, or where the halves meet: read it again
      // after the first, for the error a reading in one pass gives.
      Parser again(*this, second, lines_before);
      again.parse_rows(log, prev);
    } else {
      const auto join = [](auto& to, auto& from) { to.insert(to.end(), from.begin(), from.end()); };
      join(log.rows, later.rows);
      join(log.line, later.line);
      join(log.truth, later.truth);
      join(log.up, later.up);
    }
  }
  if (log.rows.empty())
    throw InputError(name_, 0, 0, cat("no data rows after the header (line ", header_line, ")"));
  if (geodetic()) {
    // After both halves: the origin may be the first fix of the file.
    std::string what = cat("columns ", header_.as_written[kLat], ",", header_.as_written[kLon]);
    if (header_.has(kAlt)) what += cat(",", header_.as_written[kAlt]);
    to_local_enu(log, map_.origin, what);
  }
  return log;
}

void Parser::parse_rows(PositionLog& log, PreviousRow& prev) {
  if (log.rows.capacity() == 0) reserve(log, csv_.lines_left());

  while (csv_.next()) {
    Cells cells{};
    split_row(cells);

    Measurement m;
    if (cells[kT].empty())
      fail(header_.col[kT],
           cat("empty time in column ", column_label(kT), "; every row needs a time"));
    m.t = number(cells, kT);
    if (prev.line != 0 && !(m.t > prev.t)) {
      const std::string_view how = m.t == prev.t ? " repeats the previous row's time "
                                                 : " goes backwards from the previous row's time ";
      fail(header_.col[kT], cat("time ", cells[kT], how, prev.t_text, " (line ", prev.line,
                                "); timestamps must strictly increase"));
    }
    prev.t = m.t;
    prev.t_text = cells[kT];
    prev.line = csv_.line();
    const Field fe = east(), fn = north();
    const bool pe_empty = cells[fe].empty();
    const bool pn_empty = cells[fn].empty();
    if (pe_empty && pn_empty) {
      m.has_position = false;  // a gap row: no detection at this time
    } else if (pe_empty || pn_empty) {
      const Field empty = pe_empty ? fe : fn;
      const Field full = pe_empty ? fn : fe;
      fail(header_.col[empty], cat(kNames[empty].name, " is empty but ", kNames[full].name,
                                   " is not; give both, or leave both empty for a gap row"));
    } else {
      if (fe == kLon) {
        m.z = Vec2(number(cells, fe), number(cells, fn));
        check_degrees(m.z);
      } else {
        m.z = Vec2(metres(cells, fe), metres(cells, fn));
      }
    }

    if (header_.has(kPu)) log.up.push_back(cells[kPu].empty() ? kNaN : metres(cells, kPu));
    if (header_.has(kAlt)) log.up.push_back(cells[kAlt].empty() ? kNaN : number(cells, kAlt));
    if (!cells[kSpeed].empty()) m.speed = number(cells, kSpeed);

    if (!cells[kSigma].empty()) {
      const double sigma = metres(cells, kSigma);
      if (!(sigma > 0.0))
        fail(header_.col[kSigma],
             cat("sigma ", cells[kSigma], " must be positive (a standard deviation in metres)"));
      m.R = Mat2::Identity() * (sigma * sigma);
      m.has_noise = true;
    }
    if (header_.has(kRee)) {
      const int n_empty = cells[kRee].empty() + cells[kRen].empty() + cells[kRnn].empty();
      if (n_empty != 0 && n_empty != 3)
        fail(header_.col[kRee], "r_ee, r_en, r_nn must be all given or all empty in a row");
      if (n_empty == 0) {
        const double ree = number(cells, kRee);
        const double ren = number(cells, kRen);
        const double rnn = number(cells, kRnn);
        if (!(ree > 0.0 && rnn > 0.0 && ree * rnn - ren * ren > 0.0))
          fail(header_.col[kRee], cat("covariance r_ee,r_en,r_nn is not positive definite (",
                                      cells[kRee], ", ", cells[kRen], ", ", cells[kRnn],
                                      "); need r_ee > 0, r_nn > 0, r_ee*r_nn - r_en^2 > 0"));
        m.R << ree, ren, ren, rnn;
        m.has_noise = true;
      }
    }
    if (header_.has(kTruthPe))
      log.truth.emplace_back(cells[kTruthPe].empty() ? kNaN : metres(cells, kTruthPe),
                             cells[kTruthPn].empty() ? kNaN : metres(cells, kTruthPn));

    log.rows.push_back(m);
    log.line.push_back(csv_.line());
  }
}

}  // namespace

PositionLog parse_position_log(std::string_view text, const std::string& name, const ColumnMap& map,
                               char delimiter, std::size_t* time_column) {
  Parser parser(text, name, map, delimiter ? delimiter : detect_delimiter(text));
  PositionLog log = parser.parse();
  if (time_column) *time_column = parser.time_column();
  return log;
}

PositionLog read_position_log(const std::string& path, const ColumnMap& map) {
  const std::string text = read_file(path);
  return parse_position_log(text, path, map);
}

}  // namespace tsp
