#include "run/track_csv.hpp"

#include <limits>

#include "core/error.hpp"
#include "core/memory.hpp"
#include "run/run_table.hpp"

namespace tsp {

const char* const kTrackColumns =
    "t,pe,pn,p_ee,p_en,p_nn,status,reset,innov_e,innov_n,nis,gate_ratio,gate,model,speed,heading_e,"
    "heading_n,turn_rate,centre_e,centre_n,radius";

const char* const kModeColumns = "mode_cv,mode_ct";

std::string track_header(FilterModel model) {
  std::string h = kTrackColumns;
  if (model != FilterModel::Circle) h.append(",").append(kModeColumns);
  return h;
}

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

void write_track_row(CsvWriter& w, const TrackPoint<double>& p) {
  const bool lost = p.status == TrackStatus::Lost;
  w.fixed(p.t, 6);
  w.fixed(p.belief.x.x(), 6);
  w.fixed(p.belief.x.y(), 6);
  w.exact(lost ? kNaN : p.belief.P(0, 0));
  w.exact(lost ? kNaN : p.belief.P(0, 1));
  w.exact(lost ? kNaN : p.belief.P(1, 1));
  w.text(to_string(p.status));
  w.text(to_string(p.reset));
  w.fixed(p.innovation.x(), 6);
  w.fixed(p.innovation.y(), 6);
  w.fixed(p.nis, 6);
  w.fixed(p.gate_ratio, 6);
  w.text(to_string(p.gate));
  const MotionInput<double>& u = p.model;
  const bool moving = !lost && u.kind != MotionKind::Still;
  const bool circle = !lost && u.kind == MotionKind::Circle;
  const bool paper = p.filter == FilterModel::Circle;
  w.text(lost ? "" : paper ? to_string(u.kind) : to_string(p.filter));
  w.fixed(moving ? u.speed : kNaN, 6);
  w.fixed(moving ? u.heading.x() : kNaN, 6);
  w.fixed(moving ? u.heading.y() : kNaN, 6);
  w.fixed(moving ? u.turn_rate : kNaN, 6);
  w.fixed(circle ? u.centre.x() : kNaN, 6);
  w.fixed(circle ? u.centre.y() : kNaN, 6);
  w.fixed(circle ? u.radius : kNaN, 6);
  if (!paper) {
    w.fixed(lost ? kNaN : p.modes.x(), 6);
    w.fixed(lost ? kNaN : p.modes.y(), 6);
  }
  w.end_row();
}

namespace {

std::vector<TrackRow> parse_rows(detail::RunTable& csv, const std::string& name) {
  const std::size_t t = csv.column("t"), pe = csv.column("pe"), pn = csv.column("pn");
  const std::size_t pee = csv.column("p_ee"), pen = csv.column("p_en"), pnn = csv.column("p_nn");
  const std::size_t status = csv.column("status"), reset = csv.column("reset", false);
  const std::size_t ie = csv.column("innov_e", false), in = csv.column("innov_n", false);
  const std::size_t nis = csv.column("nis", false);
  const std::size_t gate_ratio = csv.column("gate_ratio", false), gate = csv.column("gate", false);
  const std::size_t mode_cv = csv.column("mode_cv", false), mode_ct = csv.column("mode_ct", false);
  std::vector<TrackRow> rows;
  rows.reserve(csv.rows_hint());
  prefer_huge_pages(rows.data(), rows.capacity() * sizeof(rows[0]));
  while (csv.next()) {
    TrackRow r;
    r.t = csv.required_number(t);
    if (!rows.empty() && r.t <= rows.back().t) csv.fail(t, "time does not increase");
    const auto s = parse_track_status(csv.text(status));
    if (!s)
      csv.fail(status, std::string("expected a status (") + track_status_names() + "), found '" +
                           std::string(csv.text(status)) + "'");
    r.status = *s;
    const auto c = parse_reset_cause(csv.text(reset));
    if (!c)
      csv.fail(reset, std::string("expected a reset cause (") + reset_cause_names() +
                          " or empty), found '" + std::string(csv.text(reset)) + "'");
    r.reset = *c;
    r.x = {csv.number(pe), csv.number(pn)};
    // Read before the comma initializer: a bad cell throwing inside it would
    // leave it short, which Eigen asserts on while the exception unwinds.
    const double p_ee = csv.number(pee), p_en = csv.number(pen), p_nn = csv.number(pnn);
    r.P << p_ee, p_en, p_en, p_nn;
    r.innovation = {csv.number(ie), csv.number(in)};
    r.nis = csv.number(nis);
    r.gate_ratio = csv.number(gate_ratio);
    const auto g = parse_gate_kind(csv.text(gate));
    if (!g)
      csv.fail(gate, std::string("expected a gate (") + gate_kind_names() + " or empty), found '" +
                         std::string(csv.text(gate)) + "'");
    r.gate = *g;
    r.modes = {csv.number(mode_cv), csv.number(mode_ct)};
    rows.push_back(r);
  }
  if (rows.empty()) throw InputError(name, 0, 0, "a header without rows");
  return rows;
}

}  // namespace

std::vector<TrackRow> parse_track_csv(std::string_view text, const std::string& name) {
  detail::RunTable csv(text, name);
  return parse_rows(csv, name);
}

std::vector<TrackRow> read_track_csv(const std::filesystem::path& file) {
  detail::RunTable csv(file);
  return parse_rows(csv, file.string());
}

}  // namespace tsp
