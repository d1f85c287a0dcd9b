#include "run/smoothed_csv.hpp"

#include <utility>

#include "core/error.hpp"
#include "core/memory.hpp"
#include "run/run_table.hpp"

namespace tsp {

const char* const kSmoothedColumns = "t,pe,pn,p_ee,p_en,p_nn";

std::string smoothed_csv(const std::vector<SmoothedPoint>& points) {
  CsvWriter w;
  w.header(kSmoothedColumns);
  for (const SmoothedPoint& p : points) {
    w.fixed(p.t, 6);
    w.fixed(p.x.x(), 6);
    w.fixed(p.x.y(), 6);
    w.exact(p.P(0, 0));
    w.exact(p.P(0, 1));
    w.exact(p.P(1, 1));
    w.end_row();
  }
  return std::move(w.str());
}

namespace {

std::vector<SmoothedPoint> parse_rows(detail::RunTable& csv, const std::string& name) {
  const std::size_t t = csv.column("t"), pe = csv.column("pe"), pn = csv.column("pn");
  const std::size_t pee = csv.column("p_ee"), pen = csv.column("p_en"), pnn = csv.column("p_nn");
  std::vector<SmoothedPoint> rows;
  rows.reserve(csv.rows_hint());
  prefer_huge_pages(rows.data(), rows.capacity() * sizeof(rows[0]));
  while (csv.next()) {
    SmoothedPoint p;
    p.t = csv.required_number(t);
    if (!rows.empty() && p.t <= rows.back().t) csv.fail(t, "time does not increase");
    p.x = {csv.number(pe), csv.number(pn)};
    // Read before the comma initializer: a bad cell throwing inside it would
    // leave it short, which Eigen asserts on while the exception unwinds.
    const double p_ee = csv.number(pee), p_en = csv.number(pen), p_nn = csv.number(pnn);
    p.P << p_ee, p_en, p_en, p_nn;
    rows.push_back(p);
  }
  if (rows.empty()) throw InputError(name, 0, 0, "a header without rows");
  return rows;
}

}  // namespace

std::vector<SmoothedPoint> parse_smoothed_csv(std::string_view text, const std::string& name) {
  detail::RunTable csv(text, name);
  return parse_rows(csv, name);
}

std::vector<SmoothedPoint> read_smoothed_csv(const std::filesystem::path& file) {
  detail::RunTable csv(file);
  return parse_rows(csv, file.string());
}

}  // namespace tsp
