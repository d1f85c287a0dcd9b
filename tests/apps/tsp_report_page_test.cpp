// tsp-report's report.html in a real browser: headless Chromium opens a copy
// of the page with tests/apps/page/check.js injected at the start of its
// <head>, which records script errors and, after load, what the page drew
// (each chart's canvas: size and pixels of a series' colour), whether
// anything runs past a 1280 px window, and the numbers on the verdict
// cards; --dump-dom carries that out as JSON. The cards are checked against
// summary.csv and the best run against a choice made here. Skips (with the
// reason) where Chromium is not installed; the page's offline and --no-js
// forms are checked without it.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "../support/csv_table.hpp"
#include "../support/test_paths.hpp"
#include "../support/tool_runner.hpp"

namespace fs = std::filesystem;

namespace {

const std::string kBin = TSP_BINARY_DIR;
const std::string kReport = kBin + "/apps/tsp-report/tsp-report";
const std::string kFilter = kBin + "/apps/tsp-filter/tsp-filter";
const std::string kSimulate = kBin + "/apps/tsp-simulate/tsp-simulate";

using tsp::testing::Csv;
using tsp::testing::parse_csv;
using tsp::testing::slurp;
using tsp::testing::spit;

const std::vector<std::string> kEight = {"--shape",    "gerono", "--rate",  "20",
                                         "--duration", "30",     "--sigma", "0.5",
                                         "--dropout",  "0.05",   "--seed",  "7"};

// The charts the page draws, in page order.
const std::vector<std::string> kCharts = {
    "path", "error_time", "horizons", "coverage_inside", "coverage_nees", "nis", "nees"};

std::size_t count_of(const std::string& text, const std::string& piece) {
  std::size_t n = 0;
  for (std::size_t at = text.find(piece); at != std::string::npos; at = text.find(piece, at + 1))
    ++n;
  return n;
}

// The text of --dump-dom's <pre id="tsp-check">, its three escapes undone.
std::string check_output(const std::string& dom) {
  const std::string open = "<pre id=\"tsp-check\">";
  const std::size_t a = dom.rfind(open);  // the last: the page itself may quote it
  if (a == std::string::npos) return "";
  const std::size_t b = dom.find("</pre>", a);
  std::string s = dom.substr(a + open.size(), b - a - open.size()), out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.compare(i, 5, "&amp;") == 0) {
      out += '&';
      i += 4;
    } else if (s.compare(i, 4, "&lt;") == 0) {
      out += '<';
      i += 3;
    } else if (s.compare(i, 4, "&gt;") == 0) {
      out += '>';
      i += 3;
    } else {
      out += s[i];
    }
  }
  return out;
}

// A number as shown (4 significant digits, 1 decimal from 1000 up, integers
// whole) against the table's value.
void expect_shown(const std::string& shown, const std::string& table, const std::string& what) {
  ASSERT_FALSE(table.empty()) << what << " shown as " << shown << " but empty in summary.csv";
  const double v = std::stod(table), s = std::stod(shown);
  const double tolerance = std::abs(v) >= 1000 ? 0.05 : 5e-4 * std::abs(v) + 1e-12;
  EXPECT_NEAR(s, v, tolerance) << what << ": card " << shown << ", summary.csv " << table;
}

class ReportPage : public ::testing::Test {
 protected:
  tsp::testing::ToolResult run(const std::string& tool, const std::vector<std::string>& a) const {
    return scratch_.run(tool, a);
  }

  void simulate(const std::string& log, std::vector<std::string> sim) const {
    sim.insert(sim.end(), {"-o", log});
    const auto s = run(kSimulate, sim);
    ASSERT_EQ(s.code, 0) << s.err;
  }
  void filter(const std::string& log, const std::string& out, std::vector<std::string> f) const {
    f.insert(f.begin(), log);
    f.insert(f.end(), {"-o", out, "-q"});
    const auto r = run(kFilter, f);
    ASSERT_EQ(r.code, 0) << r.err;
  }

  // Chromium's path, or empty.
  std::string chromium() const {
    const auto r = scratch_.shell("command -v chromium");
    std::string p = r.out;
    while (!p.empty() && (p.back() == '\n' || p.back() == '\r'))
      p.pop_back();
    return r.code == 0 ? p : "";
  }

  // Opens `page` at 1280 px with check.js injected; the check's JSON.
  nlohmann::json open_in_chromium(const std::string& browser, const fs::path& page) const {
    std::string html = slurp(page);
    const std::string check = slurp(fs::path(TSP_SOURCE_DIR) / "tests/apps/page/check.js");
    const std::size_t head = html.find("<head>");
    EXPECT_NE(head, std::string::npos);
    html.insert(head + 6, "<script>" + check + "</script>");
    const fs::path copy = work_ / "checked.html";
    spit(copy, html);
    const auto r =
        run(browser, {"--headless", "--no-sandbox", "--disable-gpu",
                      "--user-data-dir=" + (root_ / "chromium").string(), "--window-size=1280,900",
                      "--virtual-time-budget=10000", "--dump-dom", "file://" + copy.string()});
    EXPECT_EQ(r.code, 0) << r.err;
    const std::string json = check_output(r.out);
    if (json.empty()) {
      ADD_FAILURE() << "the check script wrote nothing; chromium said: " << r.err;
      return nlohmann::json::object();
    }
    return nlohmann::json::parse(json);
  }

  // What every page must give: no script error, no overflow at 1280 px,
  // each chart of a sensible size inside the window.
  void expect_clean_and_fitting(const nlohmann::json& c,
                                const std::vector<std::string>& charts = kCharts) const {
    EXPECT_TRUE(c["errors"].empty()) << c["errors"].dump();
    EXPECT_EQ(c["innerWidth"], 1280);
    EXPECT_LE(c["scrollWidth"].get<int>(), 1280) << "the page scrolls sideways";
    EXPECT_TRUE(c["overflowing"].empty()) << "past 1280 px: " << c["overflowing"].dump();
    std::vector<std::string> ids;
    for (const auto& ch : c["charts"]) {
      ids.push_back(ch["id"]);
      EXPECT_GE(ch["width"].get<double>(), 400) << ch.dump();
      EXPECT_GE(ch["height"].get<double>(), 250) << ch.dump();
      EXPECT_LE(ch["right"].get<double>(), 1280) << ch.dump();
      EXPECT_GT(ch["drawn"].get<double>(),
                0.02 * ch["width"].get<double>() * ch["height"].get<double>())
          << "looks blank: " << ch.dump();
    }
    EXPECT_EQ(ids, charts);
  }

  // Each chart named drew series (pixels of a series' colour, not only
  // axes, grid and text).
  static void expect_series_drawn(const nlohmann::json& c, const std::set<std::string>& which) {
    for (const auto& ch : c["charts"])
      if (which.count(ch["id"])) {
        EXPECT_GT(ch["coloured"].get<int>(), 300) << "no series drawn: " << ch.dump();
      }
  }

  tsp::testing::Scratch scratch_{"tsp-report-page-test"};
  const fs::path& root_ = scratch_.root();
  const fs::path& work_ = scratch_.work();
};

TEST_F(ReportPage, ThreeRunsInChromiumCardsMatchTheSummaryAndTheBestIsMarked) {
  const std::string browser = chromium();
  if (browser.empty()) GTEST_SKIP() << "chromium not installed (scripts/setup installs it)";
  simulate("eight.csv", kEight);
  filter("eight.csv", "ekf", {});
  filter("eight.csv", "cv", {"--model", "cv"});
  filter("eight.csv", "imm", {"--model", "imm"});
  const auto r = run(kReport, {"ekf", "cv", "imm", "-o", "rep", "-q", "--interceptor", "0,-30",
                               "--interceptor-speed", "10"});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json c = open_in_chromium(browser, work_ / "rep/report.html");
  ASSERT_FALSE(c.empty());
  expect_clean_and_fitting(c);
  expect_series_drawn(c, {kCharts.begin(), kCharts.end()});
  // A drag zooms in (the x span shrinks), a double-click resets.
  ASSERT_TRUE(c.contains("zoom"));
  const auto span = [&](const char* k) {
    return c["zoom"][k][1].get<double>() - c["zoom"][k][0].get<double>();
  };
  EXPECT_LT(span("zoomed"), 0.5 * span("before")) << c["zoom"].dump();
  EXPECT_NEAR(span("reset"), span("before"), 1e-9 * span("before")) << c["zoom"].dump();

  const Csv summary = parse_csv(slurp(work_ / "rep/summary.csv"));
  ASSERT_EQ(summary.rows.size(), 3u);
  ASSERT_EQ(c["cards"].size(), 3u);
  // The best: the smallest median miss distance (an interceptor was given).
  std::size_t best = 0;
  for (std::size_t i = 1; i < summary.rows.size(); ++i)
    if (summary.num(i, "miss_median") < summary.num(best, "miss_median")) best = i;
  const std::set<std::string> must = {"filtered_rmse",     "raw_rmse",       "ratio",
                                      "intercept_horizon", "intercept_rmse", "miss_median",
                                      "miss_p95",          "nees_mean",      "nis_mean"};
  for (std::size_t i = 0; i < summary.rows.size(); ++i) {
    const auto& card = c["cards"][i];
    ASSERT_EQ(card["run"], summary.cell(i, "run"));
    EXPECT_EQ(card["best"].get<bool>(), i == best) << card["run"];
    std::set<std::string> seen;
    for (const auto& n : card["numbers"]) {
      const std::string col = n["col"];
      seen.insert(col);
      expect_shown(n["text"], summary.cell(i, col), summary.cell(i, "run") + " " + col);
    }
    for (const std::string& col : must)
      EXPECT_TRUE(seen.count(col)) << summary.cell(i, "run") << " card lacks " << col;
    // Consistent: both means inside their intervals and at most 2 of the
    // 20 innovation lags outside the band.
    const bool consistent = summary.cell(i, "nees_mean_inside") == "1" &&
                            summary.cell(i, "nis_mean_inside") == "1" &&
                            summary.num(i, "acf_e_outside") + summary.num(i, "acf_n_outside") <= 2;
    const std::string verdict = card["verdict"];
    EXPECT_EQ(verdict.find("not consistent") != std::string::npos, !consistent) << card.dump();
    EXPECT_NE(verdict.find("consistent"), std::string::npos) << card.dump();
  }
}

TEST_F(ReportPage, OneRunWithoutTruthInChromium) {
  const std::string browser = chromium();
  if (browser.empty()) GTEST_SKIP() << "chromium not installed (scripts/setup installs it)";
  simulate("eight.csv", kEight);
  // The log without its truth columns: NIS only, predictions against measurements.
  const Csv log = parse_csv(slurp(work_ / "eight.csv"));
  std::string text = "t,pe,pn\n";
  for (std::size_t i = 0; i < log.rows.size(); ++i)
    text += log.cell(i, "t") + "," + log.cell(i, "pe") + "," + log.cell(i, "pn") + "\n";
  spit(work_ / "bare.csv", text);
  filter("bare.csv", "bare", {});
  const auto r = run(kReport, {"bare", "-o", "rep", "-q"});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json c = open_in_chromium(browser, work_ / "rep/report.html");
  ASSERT_FALSE(c.empty());
  // Error, coverage and NEES need truth: those charts give way to a line saying so.
  expect_clean_and_fitting(c, {"path", "horizons", "nis"});
  expect_series_drawn(c, {"path", "horizons", "nis"});
  ASSERT_EQ(c["cards"].size(), 1u);
  EXPECT_FALSE(c["cards"][0]["best"].get<bool>()) << "one run: nothing to be best against";
  const Csv summary = parse_csv(slurp(work_ / "rep/summary.csv"));
  for (const auto& n : c["cards"][0]["numbers"])
    expect_shown(n["text"], summary.cell(0, n["col"]), n["col"]);
}

TEST_F(ReportPage, LongRunGivesASmallPageThatDraws) {
  // 100,000 rows: every series is thinned to the plot's resolution, so the
  // page stays far under the 5 MB a 1 M row run is allowed.
  simulate("long.csv", {"--rate", "100", "--duration", "1000", "--sigma", "0.5", "--seed", "3"});
  filter("long.csv", "long", {});
  const auto r = run(kReport, {"long", "-o", "rep", "-q"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_LT(fs::file_size(work_ / "rep/report.html"), 3'000'000u);
  EXPECT_GT(fs::file_size(work_ / "rep/errors.csv"), 10'000'000u) << "not a long run";
  const std::string browser = chromium();
  if (browser.empty()) GTEST_SKIP() << "chromium not installed (scripts/setup installs it)";
  const nlohmann::json c = open_in_chromium(browser, work_ / "rep/report.html");
  ASSERT_FALSE(c.empty());
  expect_clean_and_fitting(c);
  expect_series_drawn(c, {kCharts.begin(), kCharts.end()});
}

TEST_F(ReportPage, OneFileOfflineAndPngsOnlyWithNoJs) {
  simulate("eight.csv", kEight);
  filter("eight.csv", "ekf", {});
  ASSERT_EQ(run(kReport, {"ekf", "-o", "js", "-q"}).code, 0);
  ASSERT_EQ(run(kReport, {"ekf", "-o", "static", "-q", "--no-js"}).code, 0);
  const std::string js = slurp(work_ / "js/report.html");
  const std::string plain = slurp(work_ / "static/report.html");
  // Nothing fetched: no script or image from anywhere but the page itself.
  for (const std::string* page : {&js, &plain}) {
    EXPECT_EQ(count_of(*page, "<script src"), 0u);
    EXPECT_EQ(count_of(*page, "src=\"http"), 0u);
    EXPECT_EQ(count_of(*page, "href=\"http"), 0u);
    EXPECT_EQ(count_of(*page, "src=\"data:image/png;base64,"), 5u);  // the PNGs, both ways
  }
  if (fs::exists(fs::path(kBin) / "apps/tsp-report/chart.min.js")) {
    EXPECT_NE(js.find("Chart.js v3"), std::string::npos) << "Chart.js not inlined";
    EXPECT_EQ(count_of(js, "<canvas>"), kCharts.size());
  }
  EXPECT_EQ(count_of(plain, "<canvas"), 0u);
  EXPECT_EQ(plain.find("Chart.js v3"), std::string::npos);
  EXPECT_NE(plain.find("Static plots only (tsp-report --no-js)."), std::string::npos);
  // The verdict comes first either way.
  for (const std::string* page : {&js, &plain})
    EXPECT_LT(page->find("id=\"verdict\""), page->find("<table"));
}

}  // namespace
