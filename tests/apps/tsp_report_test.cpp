// End-to-end tests of tsp-report: simulated logs through the built
// tsp-simulate and tsp-filter, then tsp-report; its tables are checked
// against errors computed here from the log and the track with code of this
// file's own (a CSV split, interpolation, a 2x2 inverse), its plots by
// decoding the PNGs, and its page by what it references.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "../support/csv_table.hpp"
#include "../support/tool_runner.hpp"

namespace fs = std::filesystem;

namespace {

const std::string kBin = TSP_BINARY_DIR;
const std::string kReport = kBin + "/apps/tsp-report/tsp-report";
const std::string kFilter = kBin + "/apps/tsp-filter/tsp-filter";
const std::string kSimulate = kBin + "/apps/tsp-simulate/tsp-simulate";
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

using tsp::testing::slurp;
using tsp::testing::spit;

// ------------------------------------------------------------------ CSV

using tsp::testing::Csv;
using tsp::testing::parse_csv;
using tsp::testing::split;

// ------------------------------------------------------------------ PNG

std::uint32_t be32(const std::string& s, std::size_t at) {
  return (std::uint32_t(std::uint8_t(s[at])) << 24) |
         (std::uint32_t(std::uint8_t(s[at + 1])) << 16) |
         (std::uint32_t(std::uint8_t(s[at + 2])) << 8) | std::uint32_t(std::uint8_t(s[at + 3]));
}

struct Png {
  bool valid = false;
  std::uint32_t width = 0, height = 0;
  std::size_t colours = 0;    // distinct pixel values
  double non_background = 0;  // fraction of pixels unlike the top-left one
};

// Reads the signature and IHDR, inflates the IDAT chunks and undoes the
// scanline filters (8-bit RGB or RGBA, what matplotlib writes).
Png decode_png(const std::string& s) {
  Png png;
  if (s.size() < 33 || s.compare(0, 8, "\x89PNG\r\n\x1a\n") != 0 || s.compare(12, 4, "IHDR") != 0)
    return png;
  png.width = be32(s, 16);
  png.height = be32(s, 20);
  const int depth = std::uint8_t(s[24]), type = std::uint8_t(s[25]);
  if (depth != 8 || (type != 2 && type != 6)) return png;
  const std::size_t bpp = type == 6 ? 4 : 3, stride = png.width * bpp;
  std::string idat;
  for (std::size_t at = 8; at + 8 <= s.size();) {
    const std::uint32_t len = be32(s, at);
    const std::string kind = s.substr(at + 4, 4);
    if (kind == "IDAT") idat += s.substr(at + 8, len);
    at += 12 + len;
  }
  std::vector<unsigned char> raw((stride + 1) * png.height);
  uLongf size = raw.size();
  if (uncompress(raw.data(), &size, reinterpret_cast<const Bytef*>(idat.data()), idat.size()) !=
          Z_OK ||
      size != raw.size())
    return png;
  std::vector<unsigned char> img(stride * png.height), prev(stride, 0);
  for (std::size_t y = 0; y < png.height; ++y) {
    const unsigned char filter = raw[y * (stride + 1)];
    const unsigned char* in = &raw[y * (stride + 1) + 1];
    unsigned char* out = &img[y * stride];
    for (std::size_t x = 0; x < stride; ++x) {
      const int a = x >= bpp ? out[x - bpp] : 0, b = prev[x], c = x >= bpp ? prev[x - bpp] : 0;
      int pred = 0;
      if (filter == 1) pred = a;
      if (filter == 2) pred = b;
      if (filter == 3) pred = (a + b) / 2;
      if (filter == 4) {
        const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
        pred = (pa <= pb && pa <= pc) ? a : (pb <= pc ? b : c);
      }
      out[x] = static_cast<unsigned char>(in[x] + pred);
    }
    std::copy(out, out + stride, prev.begin());
  }
  std::set<std::uint32_t> colours;
  std::size_t differ = 0;
  for (std::size_t i = 0; i < img.size(); i += bpp) {
    std::uint32_t v = 0;
    for (std::size_t k = 0; k < bpp; ++k)
      v = (v << 8) | img[i + k];
    colours.insert(v);
    if (!std::equal(img.begin() + static_cast<long>(i), img.begin() + static_cast<long>(i + bpp),
                    img.begin()))
      ++differ;
  }
  png.colours = colours.size();
  png.non_background = double(differ) / double(png.width * png.height);
  png.valid = true;
  return png;
}

// ------------------------------------------------------------------ running

using Result = tsp::testing::ToolResult;

class ReportTool : public ::testing::Test {
 protected:
  Result run(const std::string& tool, const std::vector<std::string>& args) const {
    return scratch_.run(tool, args);
  }

  // A simulated log and a tsp-filter run on it; returns the run folder's name.
  std::string simulate_and_filter(const std::string& name, std::vector<std::string> sim,
                                  std::vector<std::string> filter = {}) const {
    sim.insert(sim.end(), {"-o", name + ".csv"});
    const Result s = run(kSimulate, sim);
    EXPECT_EQ(s.code, 0) << s;
    filter.insert(filter.begin(), name + ".csv");
    filter.insert(filter.end(), {"-o", name, "-q"});
    const Result f = run(kFilter, filter);
    EXPECT_EQ(f.code, 0) << f;
    return name;
  }

  void expect_error(const Result& r, const std::string& piece, const std::string& out) const {
    EXPECT_EQ(r.code, 1) << r;
    EXPECT_EQ(r.err.rfind("tsp-report: error: ", 0), 0u) << r;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r;
    EXPECT_NE(r.err.find(piece), std::string::npos) << r;
    EXPECT_FALSE(fs::exists(work_ / out)) << "output left behind";
  }

  tsp::testing::Scratch scratch_{"tsp-report-test"};
  const fs::path& root_ = scratch_.root();
  const fs::path& work_ = scratch_.work();
};

const std::vector<std::string> kEight = {"--shape",  "gerono",  "--rate", "20",        "--duration",
                                         "20",       "--sigma", "0.5",    "--dropout", "0.05",
                                         "--jitter", "0.002",   "--seed", "7"};

// Truth at time t from the log's rows (time, truth), linearly interpolated.
bool interpolate(const std::vector<double>& t, const std::vector<double>& e,
                 const std::vector<double>& n, double at, double& oe, double& on) {
  const auto it = std::upper_bound(t.begin(), t.end(), at);
  if (it == t.begin() || it == t.end()) {
    if (it != t.begin() && std::abs(t.back() - at) < 1e-9) {
      oe = e.back();
      on = n.back();
      return true;
    }
    return false;
  }
  const std::size_t i = static_cast<std::size_t>(it - t.begin()) - 1;
  const double f = (at - t[i]) / (t[i + 1] - t[i]);
  oe = e[i] + f * (e[i + 1] - e[i]);
  on = n[i] + f * (n[i + 1] - n[i]);
  return true;
}

TEST_F(ReportTool, SimulatedRunAgreesWithErrorsComputedHere) {
  const std::string run_dir = simulate_and_filter("eight", kEight);
  const Result r = run(kReport, {run_dir, "-o", "rep", "--no-plots"});
  ASSERT_EQ(r.code, 0) << r;
  EXPECT_NE(r.out.find("matched 400 estimates to truth, 0 unmatched"), std::string::npos) << r;

  const Csv log = parse_csv(slurp(work_ / "eight.csv"));
  const Csv track = parse_csv(slurp(work_ / run_dir / "track.csv"));
  ASSERT_EQ(log.rows.size(), 400u);
  ASSERT_EQ(track.rows.size(), log.rows.size());
  std::vector<double> t, te, tn, filtered, raw, nees, nis;
  for (std::size_t i = 0; i < log.rows.size(); ++i) {
    t.push_back(log.num(i, "t"));
    te.push_back(log.num(i, "truth_pe"));
    tn.push_back(log.num(i, "truth_pn"));
    const double de = track.num(i, "pe") - te[i], dn = track.num(i, "pn") - tn[i];
    filtered.push_back(de * de + dn * dn);
    if (!log.cell(i, "pe").empty()) {
      const double re = log.num(i, "pe") - te[i], rn = log.num(i, "pn") - tn[i];
      raw.push_back(re * re + rn * rn);
    }
    const double a = track.num(i, "p_ee"), b = track.num(i, "p_en"), d = track.num(i, "p_nn");
    nees.push_back((d * de * de - 2 * b * de * dn + a * dn * dn) / (a * d - b * b));
    if (!track.cell(i, "nis").empty()) nis.push_back(track.num(i, "nis"));
  }
  auto rms = [](const std::vector<double>& sq) {
    double s = 0;
    for (double v : sq)
      s += v;
    return std::sqrt(s / double(sq.size()));
  };
  auto mean = [](const std::vector<double>& v) {
    double s = 0;
    for (double x : v)
      s += x;
    return s / double(v.size());
  };
  std::vector<double> norms;
  for (double v : filtered)
    norms.push_back(std::sqrt(v));
  std::sort(norms.begin(), norms.end());

  const Csv summary = parse_csv(slurp(work_ / "rep/summary.csv"));
  ASSERT_EQ(summary.rows.size(), 1u);
  EXPECT_EQ(summary.cell(0, "run"), "eight");
  EXPECT_NEAR(summary.num(0, "filtered_rmse"), rms(filtered), 2e-6);
  EXPECT_NEAR(summary.num(0, "filtered_median"), (norms[199] + norms[200]) / 2, 2e-6);
  EXPECT_NEAR(summary.num(0, "filtered_max"), norms.back(), 2e-6);
  EXPECT_NEAR(summary.num(0, "raw_rmse"), rms(raw), 2e-6);
  EXPECT_NEAR(summary.num(0, "ratio"), rms(filtered) / rms(raw), 2e-6);
  EXPECT_NEAR(summary.num(0, "nees_mean"), mean(nees), 1e-4);  // P is read back from text
  EXPECT_NEAR(summary.num(0, "nis_mean"), mean(nis), 2e-6);
  EXPECT_EQ(summary.num(0, "updated") + summary.num(0, "predicted") + summary.num(0, "gated") +
                summary.num(0, "reset") + summary.num(0, "lost"),
            400);
  EXPECT_EQ(summary.num(0, "predicted"), double(400 - raw.size()));

  // Predictions: against truth interpolated to t + horizon.
  const Csv pred = parse_csv(slurp(work_ / run_dir / "predictions.csv"));
  std::map<double, std::vector<double>> sq;
  for (std::size_t i = 0; i < pred.rows.size(); ++i) {
    const double h = pred.num(i, "horizon");
    double e = 0, n = 0;
    if (!interpolate(t, te, tn, pred.num(i, "t") + h, e, n)) continue;
    const double de = pred.num(i, "pe") - e, dn = pred.num(i, "pn") - n;
    sq[h].push_back(de * de + dn * dn);
  }
  const Csv horizons = parse_csv(slurp(work_ / "rep/horizons.csv"));
  ASSERT_EQ(horizons.rows.size(), sq.size());
  for (std::size_t i = 0; i < horizons.rows.size(); ++i) {
    const double h = horizons.num(i, "horizon");
    ASSERT_TRUE(sq.count(h)) << h;
    EXPECT_EQ(horizons.num(i, "count"), double(sq[h].size())) << h;
    EXPECT_NEAR(horizons.num(i, "rmse"), rms(sq[h]), 2e-6) << h;
    // Along and across the track split the same error.
    const double along = horizons.num(i, "along_rmse"), cross = horizons.num(i, "cross_rmse");
    EXPECT_NEAR(along * along + cross * cross, rms(sq[h]) * rms(sq[h]), 1e-4) << h;
  }

  // The per-step table has one row per track row, with the same errors.
  const Csv errors = parse_csv(slurp(work_ / "rep/errors.csv"));
  ASSERT_EQ(errors.rows.size(), 400u);
  for (std::size_t i = 0; i < 400; i += 37)
    EXPECT_NEAR(errors.num(i, "err"), std::sqrt(filtered[i]), 2e-6) << i;

  const Csv consistency = parse_csv(slurp(work_ / "rep/consistency.csv"));
  ASSERT_EQ(consistency.rows.size(), 2u);
  EXPECT_EQ(consistency.cell(0, "statistic"), "nees");
  EXPECT_NEAR(consistency.num(0, "lower"), 0.050636, 1e-6);
  EXPECT_NEAR(consistency.num(0, "upper"), 7.377759, 1e-6);
  EXPECT_TRUE(fs::exists(work_ / "rep/report.json"));
  EXPECT_FALSE(fs::exists(work_ / "rep/report.html"));  // --no-plots
}

TEST_F(ReportTool, PlotsAreImagesOfTheirSizeAndThePageEmbedsThem) {
  const std::string a = simulate_and_filter("eight", kEight);
  // The same log with another process noise: a second run to compare.
  const Result b = run(kFilter, {"eight.csv", "-o", "eight-q03", "-q", "--q", "0.3"});
  ASSERT_EQ(b.code, 0) << b;
  const Result r = run(kReport, {a, "eight-q03", "-o", "rep"});
  ASSERT_EQ(r.code, 0) << r;
  const std::map<std::string, std::pair<std::uint32_t, std::uint32_t>> sizes = {
      {"path.png", {800, 800}},
      {"error_time.png", {1000, 500}},
      {"horizons.png", {800, 500}},
      {"consistency.png", {1000, 700}}};
  for (const auto& [name, size] : sizes) {
    const Png png = decode_png(slurp(work_ / "rep" / name));
    ASSERT_TRUE(png.valid) << name;
    EXPECT_EQ(png.width, size.first) << name;
    EXPECT_EQ(png.height, size.second) << name;
    EXPECT_GT(png.colours, 20u) << name << " looks blank";
    EXPECT_GT(png.non_background, 0.02) << name << " looks blank";
  }
  const std::string html = slurp(work_ / "rep/report.html");
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  // Everything it references is embedded: every src/href is a data: URI.
  std::size_t images = 0;
  for (const std::string attr : {"src=", "href=", "url("}) {
    for (std::size_t at = html.find(attr); at != std::string::npos; at = html.find(attr, at + 1)) {
      const std::string value = html.substr(at + attr.size(), 40);
      EXPECT_TRUE(value.rfind("\"data:", 0) == 0 || value.rfind("'data:", 0) == 0) << attr << value;
      if (value.rfind("\"data:image/png;base64,", 0) == 0) ++images;
    }
  }
  EXPECT_EQ(images, 4u);
  EXPECT_NE(html.find("<table>"), std::string::npos);
  // Two runs: one comparison table, best values marked.
  EXPECT_NE(html.find("<td class=\"best\">"), std::string::npos);
  EXPECT_NE(html.find("eight-q03"), std::string::npos);
  const Csv summary = parse_csv(slurp(work_ / "rep/summary.csv"));
  ASSERT_EQ(summary.rows.size(), 2u);
  EXPECT_EQ(summary.cell(1, "run"), "eight-q03");
}

// Truth from a file whose clock runs 0.25 s behind the log's: with the
// offset the errors are the log-truth errors; without it they are not.
TEST_F(ReportTool, TruthFileWithATimeOffset) {
  const std::string run_dir = simulate_and_filter("eight", kEight);
  const Csv log = parse_csv(slurp(work_ / "eight.csv"));
  std::ostringstream csv, tum;
  csv.precision(12);
  tum.precision(12);
  csv << "t,pe,pn\n";
  tum << "# timestamp tx ty tz qx qy qz qw\n";
  for (std::size_t i = 0; i < log.rows.size(); ++i) {
    const double t = log.num(i, "t") - 0.25;
    csv << t << "," << log.cell(i, "truth_pe") << "," << log.cell(i, "truth_pn") << "\n";
    tum << t << " " << log.cell(i, "truth_pe") << " " << log.cell(i, "truth_pn") << " 0 0 0 0 1\n";
  }
  spit(work_ / "truth.csv", csv.str());
  spit(work_ / "truth.tum", tum.str());
  ASSERT_EQ(run(kReport, {run_dir, "-o", "own", "--no-plots"}).code, 0);
  const Result shifted = run(kReport, {run_dir, "-o", "csv", "--no-plots", "--truth", "truth.csv",
                                       "--time-offset", "0.25", "--max-dt", "0.06"});
  ASSERT_EQ(shifted.code, 0) << shifted;
  const Result tum_run = run(kReport, {run_dir, "-o", "tum", "--no-plots", "--truth", "truth.tum",
                                       "--time-offset", "0.25"});
  ASSERT_EQ(tum_run.code, 0) << tum_run;
  // The same settings from a config file.
  spit(work_ / "report.toml", "truth=\"truth.csv\"\ntime-offset=0.25\nmax-dt=0.06\n");
  const Result configured =
      run(kReport, {run_dir, "-o", "conf", "--no-plots", "--config", "report.toml"});
  ASSERT_EQ(configured.code, 0) << configured;
  EXPECT_EQ(slurp(work_ / "conf/summary.csv"), slurp(work_ / "csv/summary.csv"));
  const Result unshifted =
      run(kReport, {run_dir, "-o", "raw", "--no-plots", "--truth", "truth.csv"});
  ASSERT_EQ(unshifted.code, 0) << unshifted;

  const Csv own = parse_csv(slurp(work_ / "own/summary.csv"));
  const Csv with_offset = parse_csv(slurp(work_ / "csv/summary.csv"));
  const Csv from_tum = parse_csv(slurp(work_ / "tum/summary.csv"));
  const Csv without = parse_csv(slurp(work_ / "raw/summary.csv"));
  EXPECT_NEAR(with_offset.num(0, "filtered_rmse"), own.num(0, "filtered_rmse"), 1e-5);
  EXPECT_NEAR(from_tum.num(0, "filtered_rmse"), own.num(0, "filtered_rmse"), 1e-5);
  EXPECT_EQ(with_offset.num(0, "matched"), 400);
  // Without the offset the track after the last truth time has no truth,
  // and the rest is compared with where the target was 0.25 s later (~1.1 m).
  const double last_truth = log.num(log.rows.size() - 1, "t") - 0.25;
  double after = 0;
  for (std::size_t i = 0; i < log.rows.size(); ++i)
    if (log.num(i, "t") > last_truth) ++after;
  EXPECT_GE(after, 5);
  EXPECT_EQ(without.num(0, "unmatched"), after);
  EXPECT_EQ(without.num(0, "matched"), 400 - after);
  EXPECT_GT(without.num(0, "filtered_rmse"), 2 * own.num(0, "filtered_rmse"));
}

// Without truth: NIS only, and predictions scored against the later
// measurements; taking the measurement noise out of those gives about the
// error against truth of the same predictions.
TEST_F(ReportTool, LogWithoutTruthScoresAgainstMeasurements) {
  const std::string run_dir = simulate_and_filter("eight", kEight);
  ASSERT_EQ(run(kReport, {run_dir, "-o", "with", "--no-plots"}).code, 0);
  std::string text;
  for (const auto& row : parse_csv(slurp(work_ / "eight.csv")).rows)
    text += row[0] + "," + row[1] + "," + row[2] + "\n";
  spit(work_ / "eight.csv", "t,pe,pn\n" + text);
  const Result r = run(kReport, {run_dir, "-o", "rep"});
  ASSERT_EQ(r.code, 0) << r;
  EXPECT_NE(r.out.find("no truth"), std::string::npos) << r;
  const Csv summary = parse_csv(slurp(work_ / "rep/summary.csv"));
  EXPECT_EQ(summary.cell(0, "filtered_rmse"), "");
  EXPECT_EQ(summary.cell(0, "nees_mean"), "");
  EXPECT_EQ(summary.cell(0, "intercept_rmse"), "");
  EXPECT_NE(summary.cell(0, "nis_mean"), "");
  EXPECT_TRUE(decode_png(slurp(work_ / "rep/consistency.png")).valid);

  const Csv truth = parse_csv(slurp(work_ / "with/horizons.csv"));
  const Csv meas = parse_csv(slurp(work_ / "rep/horizons.csv"));
  ASSERT_EQ(meas.rows.size(), 4u);
  ASSERT_EQ(truth.rows.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(truth.cell(i, "against"), "truth");
    EXPECT_EQ(meas.cell(i, "against"), "measurements");
    EXPECT_EQ(meas.cell(i, "along_rmse"), "");  // a measured direction is noise
    // R = 0.25 I (the run's default), so trace(R) = 0.5 m^2.
    EXPECT_NEAR(meas.num(i, "noise_ms"), 0.5, 1e-9);
    const double rmse = meas.num(i, "rmse");
    EXPECT_NEAR(meas.num(i, "rmse_noise_removed"), std::sqrt(rmse * rmse - 0.5), 2e-6);
    EXPECT_GT(rmse, truth.num(i, "rmse"));
    EXPECT_NEAR(meas.num(i, "rmse_noise_removed"), truth.num(i, "rmse"),
                0.15 * truth.num(i, "rmse"))
        << "horizon " << meas.cell(i, "horizon");
  }
}

// The final-point error at the interception horizon is that horizon's row.
TEST_F(ReportTool, FinalPointErrorAtTheInterceptionHorizon) {
  const std::string run_dir = simulate_and_filter("eight", kEight);
  ASSERT_EQ(run(kReport, {run_dir, "-o", "longest", "--no-plots"}).code, 0);
  ASSERT_EQ(run(kReport, {run_dir, "-o", "one", "--no-plots", "--intercept", "1"}).code, 0);
  const Csv horizons = parse_csv(slurp(work_ / "one/horizons.csv"));
  const Csv longest = parse_csv(slurp(work_ / "longest/summary.csv"));
  const Csv one = parse_csv(slurp(work_ / "one/summary.csv"));
  EXPECT_EQ(longest.num(0, "intercept_horizon"), 3);
  EXPECT_EQ(longest.cell(0, "intercept_rmse"), horizons.cell(3, "rmse"));
  EXPECT_EQ(one.num(0, "intercept_horizon"), 1);
  EXPECT_EQ(one.cell(0, "intercept_rmse"), horizons.cell(1, "rmse"));
  EXPECT_EQ(one.cell(0, "intercept_p95"), horizons.cell(1, "p95"));
  expect_error(
      run(kReport, {run_dir, "-o", "rep", "--intercept", "1.5"}),
      "no predictions at the interception horizon 1.5 s (the run predicts at 0.5, 1, 2, 3)", "rep");
}

// The log is read back with the column names the run mapped (config.toml).
TEST_F(ReportTool, ReadsTheLogWithTheRunsColumnNames) {
  simulate_and_filter("eight", kEight);
  std::string text = slurp(work_ / "eight.csv");
  const std::size_t header = text.find("\nt,pe,pn");
  ASSERT_NE(header, std::string::npos);
  text.replace(header + 1, 1, "stamp");
  spit(work_ / "mapped.csv", text);
  ASSERT_EQ(run(kFilter, {"mapped.csv", "--col-t", "stamp", "-o", "mapped", "-q"}).code, 0);
  const Result r = run(kReport, {"mapped", "eight", "-o", "rep", "--no-plots"});
  ASSERT_EQ(r.code, 0) << r;
  const Csv summary = parse_csv(slurp(work_ / "rep/summary.csv"));
  ASSERT_EQ(summary.rows.size(), 2u);
  EXPECT_EQ(summary.num(0, "matched"), 400);
  EXPECT_EQ(summary.cell(0, "filtered_rmse"), summary.cell(1, "filtered_rmse"));
}

TEST_F(ReportTool, BadInputsAreOneLineAndLeaveNothing) {
  fs::create_directories(work_ / "empty");
  expect_error(run(kReport, {"empty", "-o", "rep"}), "not a tsp-filter output folder", "rep");
  expect_error(run(kReport, {"missing", "-o", "rep"}), "missing", "rep");

  const std::string run_dir = simulate_and_filter("eight", kEight);
  expect_error(run(kReport, {run_dir, "-o", "rep", "--time-offset", "1000"}),
               "truth never overlaps the track in time", "rep");

  fs::copy(work_ / run_dir, work_ / "broken");
  spit(work_ / "broken/track.csv", "t,pe,pn\n0,1,2\n");
  expect_error(run(kReport, {"broken", "-o", "rep"}), "no column 'p_ee'", "rep");

  fs::copy(work_ / run_dir, work_ / "moved");
  spit(work_ / "moved/summary.json", R"({"tool": "tsp-filter", "input": "gone.csv"})");
  expect_error(run(kReport, {"moved", "-o", "rep"}), "gone.csv", "rep");

  fs::copy(work_ / run_dir, work_ / "other-log");
  spit(work_ / "short.csv", "t,pe,pn\n0,1,2\n1,2,3\n");
  spit(work_ / "other-log/summary.json", R"({"tool": "tsp-filter", "input": "short.csv"})");
  expect_error(run(kReport, {"other-log", "-o", "rep"}), "not the log of this run", "rep");

  // Truth that states other units or another frame than the contract's.
  spit(work_ / "feet.csv", "# units: s, ft, local ENU\nt,pe,pn\n0,0,0\n1,1,1\n");
  expect_error(run(kReport, {run_dir, "-o", "rep", "--truth", "feet.csv"}),
               "feet.csv:1: states units: s, ft, local ENU", "rep");
  spit(work_ / "ned.csv", "# frame: local NED\nt,pe,pn\n0,0,0\n1,1,1\n");
  expect_error(run(kReport, {run_dir, "-o", "rep", "--truth", "ned.csv"}), "frame: local NED",
               "rep");

  spit(work_ / "late.csv", "t,pe,pn\n500,0,0\n501,1,1\n");
  expect_error(run(kReport, {run_dir, "-o", "rep", "--truth", "late.csv"}), "never overlaps",
               "rep");

  const Result bad_flag = run(kReport, {run_dir, "-o", "rep", "--max-dt", "-1"});
  EXPECT_EQ(bad_flag.code, 2) << bad_flag;
  EXPECT_FALSE(fs::exists(work_ / "rep"));
}

}  // namespace
