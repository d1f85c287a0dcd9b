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
#include <cstdio>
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
#include "../support/test_paths.hpp"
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

// A run with smoothed.csv (tsp-filter --smooth) is scored beside its
// forward track, computed here from the files; a run without one adds
// nothing, and a report of such runs alone has the columns of before.
TEST_F(ReportTool, SmoothedRunShowsItsRmseAndRatio) {
  const std::string smooth = simulate_and_filter("eight", kEight, {"--smooth"});
  const std::string plain = simulate_and_filter("plain", kEight);
  const Result r = run(kReport, {smooth, plain, "-o", "rep", "--no-plots"});
  ASSERT_EQ(r.code, 0) << r;

  const Csv log = parse_csv(slurp(work_ / "eight.csv"));
  const Csv track = parse_csv(slurp(work_ / smooth / "track.csv"));
  const Csv smoothed = parse_csv(slurp(work_ / smooth / "smoothed.csv"));
  ASSERT_EQ(smoothed.rows.size(), log.rows.size());
  double se_s = 0, se_f = 0;
  for (std::size_t i = 0; i < log.rows.size(); ++i) {
    const double te = log.num(i, "truth_pe"), tn = log.num(i, "truth_pn");
    se_s += std::pow(smoothed.num(i, "pe") - te, 2) + std::pow(smoothed.num(i, "pn") - tn, 2);
    se_f += std::pow(track.num(i, "pe") - te, 2) + std::pow(track.num(i, "pn") - tn, 2);
  }
  const double rmse = std::sqrt(se_s / double(log.rows.size()));
  const double ratio = std::sqrt(se_s / se_f);
  EXPECT_LT(ratio, 0.8);

  const Csv summary = parse_csv(slurp(work_ / "rep/summary.csv"));
  ASSERT_EQ(summary.rows.size(), 2u);
  EXPECT_NEAR(summary.num(0, "smoothed_rmse"), rmse, 2e-6);
  EXPECT_NEAR(summary.num(0, "smoothed_ratio"), ratio, 2e-6);
  EXPECT_EQ(summary.cell(1, "smoothed_rmse"), "");
  EXPECT_EQ(summary.cell(1, "smoothed_ratio"), "");
  char line[128];
  std::snprintf(line, sizeof line, "smoothed (smoothed.csv): %.3f m RMSE (smoothed/filtered %.2f)",
                rmse, ratio);
  EXPECT_NE(r.out.find(line), std::string::npos) << r;
  EXPECT_EQ(r.out.find("smoothed", r.out.find("tsp-report: plain")), std::string::npos) << r;

  const Result alone = run(kReport, {plain, "-o", "rep2", "--no-plots"});
  ASSERT_EQ(alone.code, 0) << alone;
  EXPECT_EQ(slurp(work_ / "rep2/summary.csv").find("smoothed"), std::string::npos);
  EXPECT_EQ(slurp(work_ / "rep2/report.json").find("smoothed"), std::string::npos);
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
      {"coverage.png", {1000, 450}},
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
  EXPECT_EQ(images, 5u);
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

// Truth from another system every 0.3 s, its stamps between the track's
// (20 Hz): interpolation within the default 0.1 s finds no truth on both
// sides and says the spacing is why; --association nearest pairs as evo's
// associate_trajectories does (the shorter truth walked, each stamp with its
// nearest track row within --max-dt), and its RMSE is evo's APE on those
// pairs, computed here from track.csv.
TEST_F(ReportTool, TruthAtAnotherRateNearestAsEvo) {
  const std::string run_dir = simulate_and_filter("eight", kEight);
  const Csv log = parse_csv(slurp(work_ / "eight.csv"));
  std::vector<double> lt, le, ln;
  for (std::size_t i = 0; i < log.rows.size(); ++i) {
    lt.push_back(log.num(i, "t"));
    le.push_back(log.num(i, "truth_pe"));
    ln.push_back(log.num(i, "truth_pn"));
  }
  std::ostringstream csv;
  csv.precision(12);
  csv << "t,pe,pn\n";
  std::vector<double> tt, te, tn;
  for (int k = 0; 0.3 * k + 0.013 < lt.back(); ++k) {
    double e = 0, n = 0;
    if (!interpolate(lt, le, ln, 0.3 * k + 0.013, e, n)) continue;
    tt.push_back(0.3 * k + 0.013);
    te.push_back(e);
    tn.push_back(n);
    csv << tt.back() << "," << e << "," << n << "\n";
  }
  spit(work_ / "slow.csv", csv.str());

  const Result interpolated =
      run(kReport, {run_dir, "-o", "i", "--no-plots", "--truth", "slow.csv"});
  expect_error(interpolated, "although the spans overlap (track 0..", "i");
  EXPECT_NE(interpolated.err.find(
                "): truth spacing 0.3 s, --max-dt 0.1 s: try --max-dt 0.3 or --association "
                "nearest\n"),
            std::string::npos)
      << interpolated;

  const Result nearest = run(kReport, {run_dir, "-o", "n", "--no-plots", "--truth", "slow.csv",
                                       "--association", "nearest"});
  ASSERT_EQ(nearest.code, 0) << nearest;
  // The estimated trajectory evo would read: the rows with an estimate.
  const Csv track = parse_csv(slurp(work_ / run_dir / "track.csv"));
  std::vector<double> et, ee, en;
  for (std::size_t i = 0; i < track.rows.size(); ++i)
    if (!track.cell(i, "pe").empty()) {
      et.push_back(track.num(i, "t"));
      ee.push_back(track.num(i, "pe"));
      en.push_back(track.num(i, "pn"));
    }
  ASSERT_LT(tt.size(), et.size());  // truth is evo's shorter side
  double sum = 0;
  std::size_t pairs = 0;
  for (std::size_t k = 0; k < tt.size(); ++k) {
    std::size_t best = 0;  // numpy's argmin: the first of the nearest
    for (std::size_t i = 1; i < et.size(); ++i)
      if (std::abs(et[i] - tt[k]) < std::abs(et[best] - tt[k])) best = i;
    if (std::abs(et[best] - tt[k]) > 0.1) continue;
    const double de = ee[best] - te[k], dn = en[best] - tn[k];
    sum += de * de + dn * dn;
    ++pairs;
  }
  ASSERT_GT(pairs, 50u);
  const Csv summary = parse_csv(slurp(work_ / "n/summary.csv"));
  EXPECT_EQ(summary.num(0, "matched"), static_cast<double>(pairs));
  EXPECT_NEAR(summary.num(0, "filtered_rmse"), std::sqrt(sum / static_cast<double>(pairs)), 1e-6);
}

// A log in latitude and longitude and a truth file in them too: the truth
// is placed around the log's origin (its first fix here), so the errors are
// those of the same log in metres against its own truth columns; truth in
// degrees for a log in metres has no shared origin and is refused.
TEST_F(ReportTool, TruthInLatitudeAndLongitudeIsPlacedAroundTheLogsOrigin) {
  const std::string metres_run = simulate_and_filter("eight", kEight);
  const Csv log = parse_csv(slurp(work_ / "eight.csv"));
  // The tangent plane at the origin, WGS84's radii: under 0.1 mm off at 20 m.
  const double lat0 = 47.3977419, lon0 = 8.5455938, a = 6378137, f = 1 / 298.257223563;
  const double e2 = f * (2 - f), rad = 3.14159265358979323846 / 180;
  const double s0 = std::sin(lat0 * rad);
  const double r_n = a / std::sqrt(1 - e2 * s0 * s0), r_m = r_n * (1 - e2) / (1 - e2 * s0 * s0);
  const auto lat = [&](double pn) { return lat0 + pn / r_m / rad; };
  const auto lon = [&](double pe) { return lon0 + pe / (r_n * std::cos(lat0 * rad)) / rad; };
  std::ostringstream gps, truth;
  gps.precision(15);
  truth.precision(15);
  gps << "t,lat,lon\n";
  truth << "t,lat,lon\n";
  for (std::size_t i = 0; i < log.rows.size(); ++i) {
    if (log.cell(i, "pe").empty())
      gps << log.cell(i, "t") << ",,\n";
    else
      gps << log.cell(i, "t") << "," << lat(log.num(i, "pn")) << "," << lon(log.num(i, "pe"))
          << "\n";
    truth << log.cell(i, "t") << "," << lat(log.num(i, "truth_pn")) << ","
          << lon(log.num(i, "truth_pe")) << "\n";
  }
  spit(work_ / "gps.csv", gps.str());
  spit(work_ / "truth_gps.csv", truth.str());
  // The origin given is where pe = pn = 0 of the simulated log.
  ASSERT_EQ(run(kFilter, {"gps.csv", "-o", "gps", "-q", "--origin", "47.3977419,8.5455938"}).code,
            0);

  ASSERT_EQ(run(kReport, {metres_run, "-o", "own", "--no-plots"}).code, 0);
  const Result placed =
      run(kReport, {"gps", "-o", "placed", "--no-plots", "--truth", "truth_gps.csv"});
  ASSERT_EQ(placed.code, 0) << placed;
  const Csv own = parse_csv(slurp(work_ / "own/summary.csv"));
  const Csv from_degrees = parse_csv(slurp(work_ / "placed/summary.csv"));
  EXPECT_EQ(from_degrees.num(0, "matched"), own.num(0, "matched"));
  EXPECT_NEAR(from_degrees.num(0, "filtered_rmse"), own.num(0, "filtered_rmse"), 1e-3);
  EXPECT_NEAR(from_degrees.num(0, "raw_rmse"), own.num(0, "raw_rmse"), 1e-3);

  expect_error(run(kReport, {metres_run, "-o", "mixed", "--no-plots", "--truth", "truth_gps.csv"}),
               "truth_gps.csv: truth in latitude and longitude, but the log ", "mixed");
}

// Without truth: NIS only, and predictions scored against the later
// measurements; taking the measurement noise out of those gives about the
// error against truth of the same predictions.
TEST_F(ReportTool, LogWithoutTruthScoresAgainstMeasurements) {
  // R given (not estimated from the log), for the noise removed by hand below.
  const std::string run_dir = simulate_and_filter("eight", kEight, {"--sigma", "0.5"});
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
    // R = 0.25 I (--sigma 0.5), so trace(R) = 0.5 m^2.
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

// ------------------------------------------------------------------ predictions, worked here

// The 95% ellipse of 2 dof: chi2inv(0.95, 2) = -2 ln 0.05.
const double kEllipse95 = -2 * std::log(0.05);

double percentile_here(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double rank = q / 100 * double(v.size() - 1);
  const std::size_t lo = std::size_t(rank), hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (rank - double(lo)) * (v[hi] - v[lo]);
}

struct LogTruth {
  std::vector<double> t, e, n;
  explicit LogTruth(const Csv& log) {
    for (std::size_t i = 0; i < log.rows.size(); ++i) {
      t.push_back(log.num(i, "t"));
      e.push_back(log.num(i, "truth_pe"));
      n.push_back(log.num(i, "truth_pn"));
    }
  }
  bool at(double when, double& oe, double& on) const { return interpolate(t, e, n, when, oe, on); }
};

// Per prediction of predictions.csv: its error against the log's truth and
// its NEES with the 2x2 inverse written out; NaN where truth is missing.
struct Scored {
  double t, horizon, err_sq, nees;
  std::string source;
};
std::vector<Scored> score_here(const Csv& pred, const LogTruth& truth) {
  std::vector<Scored> out;
  for (std::size_t i = 0; i < pred.rows.size(); ++i) {
    const double t = pred.num(i, "t"), h = pred.num(i, "horizon");
    double e = 0, n = 0;
    if (!truth.at(t + h, e, n)) continue;
    const double de = pred.num(i, "pe") - e, dn = pred.num(i, "pn") - n;
    const double a = pred.num(i, "p_ee"), b = pred.num(i, "p_en"), d = pred.num(i, "p_nn");
    out.push_back({t, h, de * de + dn * dn,
                   (d * de * de - 2 * b * de * dn + a * dn * dn) / (a * d - b * b),
                   pred.cell(i, "source")});
  }
  return out;
}

TEST_F(ReportTool, PredictionCoveragePooledAndPerPredictor) {
  const std::string run_dir = simulate_and_filter("eight", kEight);
  const Result r = run(kReport, {run_dir, "-o", "rep", "--no-plots"});
  ASSERT_EQ(r.code, 0) << r;
  EXPECT_NE(r.out.find("inside the 95% ellipse"), std::string::npos) << r;
  const LogTruth truth(parse_csv(slurp(work_ / "eight.csv")));
  const std::vector<Scored> scored =
      score_here(parse_csv(slurp(work_ / run_dir / "predictions.csv")), truth);

  const Csv horizons = parse_csv(slurp(work_ / "rep/horizons.csv"));
  const std::vector<std::string> tail(horizons.header.end() - 4, horizons.header.end());
  EXPECT_EQ(tail, (std::vector<std::string>{"inside95", "nees_mean", "nees_lower", "nees_upper"}));
  ASSERT_EQ(horizons.rows.size(), 4u);
  for (std::size_t i = 0; i < horizons.rows.size(); ++i) {
    const double h = horizons.num(i, "horizon");
    double inside = 0, sum = 0, n = 0;
    for (const Scored& p : scored)
      if (p.horizon == h) {
        inside += p.nees <= kEllipse95;
        sum += p.nees;
        ++n;
      }
    ASSERT_EQ(horizons.num(i, "count"), n) << h;
    EXPECT_NEAR(horizons.num(i, "inside95"), inside / n, 1.01 / n) << h;  // one on the edge
    EXPECT_NEAR(horizons.num(i, "nees_mean"), sum / n, 1e-3 * sum / n) << h;
    EXPECT_LT(horizons.num(i, "nees_lower"), 2) << h;
    EXPECT_GT(horizons.num(i, "nees_upper"), 2) << h;
  }

  // Per predictor: the rows of predictions.csv with that source.
  const Csv by_source = parse_csv(slurp(work_ / "rep/horizons_by_source.csv"));
  ASSERT_FALSE(by_source.rows.empty());
  std::map<double, double> counted;
  for (std::size_t i = 0; i < by_source.rows.size(); ++i) {
    const double h = by_source.num(i, "horizon");
    const std::string source = by_source.cell(i, "source");
    double sq = 0, sum = 0, n = 0;
    for (const Scored& p : scored)
      if (p.horizon == h && p.source == source) {
        sq += p.err_sq;
        sum += p.nees;
        ++n;
      }
    ASSERT_GT(n, 0) << source << " " << h;
    EXPECT_EQ(by_source.num(i, "count"), n) << source << " " << h;
    EXPECT_NEAR(by_source.num(i, "rmse"), std::sqrt(sq / n), 2e-6) << source << " " << h;
    EXPECT_NEAR(by_source.num(i, "nees_mean"), sum / n, 1e-3 * sum / n) << source << " " << h;
    counted[h] += n;
  }
  for (std::size_t i = 0; i < horizons.rows.size(); ++i)
    EXPECT_EQ(counted[horizons.num(i, "horizon")], horizons.num(i, "count"));
}

TEST_F(ReportTool, FromTimeScoresOnlyTheRowsAfterIt) {
  const std::string run_dir = simulate_and_filter("eight", kEight);
  const Result r = run(kReport, {run_dir, "-o", "rep", "--no-plots", "--from-t", "8"});
  ASSERT_EQ(r.code, 0) << r;
  const Csv log = parse_csv(slurp(work_ / "eight.csv"));
  const Csv track = parse_csv(slurp(work_ / run_dir / "track.csv"));
  double sq = 0, nis = 0, rows = 0, nis_n = 0, before = 0;
  for (std::size_t i = 0; i < track.rows.size(); ++i) {
    if (track.num(i, "t") < 8) {
      ++before;
      continue;
    }
    const double de = track.num(i, "pe") - log.num(i, "truth_pe");
    const double dn = track.num(i, "pn") - log.num(i, "truth_pn");
    sq += de * de + dn * dn;
    ++rows;
    if (!track.cell(i, "nis").empty()) {
      nis += track.num(i, "nis");
      ++nis_n;
    }
  }
  ASSERT_GT(before, 100);
  EXPECT_NE(r.out.find("scored from t = 8 s: the " + std::to_string(int(before)) +
                       " rows before it left out"),
            std::string::npos)
      << r;
  const Csv summary = parse_csv(slurp(work_ / "rep/summary.csv"));
  EXPECT_EQ(summary.num(0, "rows"), rows);
  EXPECT_EQ(summary.num(0, "matched"), rows);
  EXPECT_NEAR(summary.num(0, "filtered_rmse"), std::sqrt(sq / rows), 2e-6);
  EXPECT_NEAR(summary.num(0, "nis_mean"), nis / nis_n, 2e-6);

  const LogTruth truth(log);
  const std::vector<Scored> scored =
      score_here(parse_csv(slurp(work_ / run_dir / "predictions.csv")), truth);
  const Csv horizons = parse_csv(slurp(work_ / "rep/horizons.csv"));
  ASSERT_EQ(horizons.rows.size(), 4u);
  for (std::size_t i = 0; i < horizons.rows.size(); ++i) {
    const double h = horizons.num(i, "horizon");
    double hsq = 0, n = 0;
    for (const Scored& p : scored)
      if (p.horizon == h && p.t >= 8) {
        hsq += p.err_sq;
        ++n;
      }
    EXPECT_EQ(horizons.num(i, "count"), n) << h;
    EXPECT_NEAR(horizons.num(i, "rmse"), std::sqrt(hsq / n), 2e-6) << h;
  }
  const std::string json = slurp(work_ / "rep/report.json");
  EXPECT_NE(json.find("\"from_t\": 8"), std::string::npos);
  EXPECT_NE(json.find("\"rows_before_from_t\": " + std::to_string(int(before))), std::string::npos);
}

// The predicted path of each decision from the run's files: the filtered
// position at h = 0, then the predictions.
struct PathHere {
  double t = 0;
  std::vector<double> h, e, n;
  void at(double when, double& oe, double& on) const {
    std::size_t k = 1;
    while (k + 1 < h.size() && h[k] < when)
      ++k;
    const double f = (when - h[k - 1]) / (h[k] - h[k - 1]);
    oe = e[k - 1] + f * (e[k] - e[k - 1]);
    on = n[k - 1] + f * (n[k] - n[k - 1]);
  }
};

std::vector<PathHere> paths_here(const Csv& track, const Csv& pred) {
  std::map<std::string, std::size_t> row_at;  // t as written, in both files
  for (std::size_t i = 0; i < track.rows.size(); ++i)
    row_at[track.cell(i, "t")] = i;
  std::vector<PathHere> out;
  std::string last;
  for (std::size_t i = 0; i < pred.rows.size(); ++i) {
    if (out.empty() || pred.cell(i, "t") != last) {
      last = pred.cell(i, "t");
      const std::size_t r = row_at.at(last);
      out.push_back({pred.num(i, "t"), {0}, {track.num(r, "pe")}, {track.num(r, "pn")}});
    }
    out.back().h.push_back(pred.num(i, "horizon"));
    out.back().e.push_back(pred.num(i, "pe"));
    out.back().n.push_back(pred.num(i, "pn"));
  }
  return out;
}

// The least |P(h) - I| - V h over a fine scan of the path (<= 0: reachable),
// and the first h where it is <= 0.
double scan_reach(const PathHere& p, double ie, double in, double v, double& first) {
  double least = 1e300;
  first = kNaN;
  for (double h = 0; h <= p.h.back() + 1e-12; h += 1e-4) {
    double e = 0, n = 0;
    p.at(h, e, n);
    const double g = std::hypot(e - ie, n - in) - v * h;
    least = std::min(least, g);
    if (g <= 0 && std::isnan(first)) first = h;
  }
  return least;
}

TEST_F(ReportTool, InterceptionAgreesWithAScanMadeHere) {
  const std::string run_dir = simulate_and_filter("eight", kEight);
  const Result r =
      run(kReport, {run_dir, "-o", "rep", "--interceptor", "0,-30", "--interceptor-speed", "10"});
  ASSERT_EQ(r.code, 0) << r;
  EXPECT_NE(r.out.find("interception (interceptor at (0, -30) m, 10 m/s)"), std::string::npos) << r;
  for (const char* f : {"interception.csv", "interception_by_source.csv", "horizons_by_source.csv",
                        "coverage.png", "report.html"})
    EXPECT_TRUE(fs::exists(work_ / "rep" / f)) << f;
  const Csv decisions = parse_csv(slurp(work_ / "rep/interception.csv"));
  EXPECT_EQ(decisions.header, (std::vector<std::string>{"run", "t", "h_star", "aim_e", "aim_n",
                                                        "miss", "reachable", "source"}));
  const std::vector<PathHere> paths =
      paths_here(parse_csv(slurp(work_ / run_dir / "track.csv")),
                 parse_csv(slurp(work_ / run_dir / "predictions.csv")));
  const LogTruth truth(parse_csv(slurp(work_ / "eight.csv")));
  ASSERT_EQ(decisions.rows.size(), paths.size());
  std::size_t reachable = 0, reachable_here = 0, edge = 0;
  std::vector<double> misses;
  std::map<std::string, double> per_source;
  for (std::size_t i = 0; i < paths.size(); ++i) {
    const PathHere& p = paths[i];
    ASSERT_EQ(decisions.num(i, "t"), p.t);
    double first = 0;
    const double least = scan_reach(p, 0, -30, 10, first);
    const bool hit = decisions.num(i, "reachable") == 1;
    reachable += hit;
    if (std::abs(least) < 1e-3) {
      ++edge;  // grazing: too close to call by a scan
    } else {
      reachable_here += least < 0;
      ASSERT_EQ(hit, least < 0) << "t = " << p.t << ", least " << least;
    }
    if (!hit) {
      EXPECT_EQ(decisions.cell(i, "h_star"), "");
      EXPECT_EQ(decisions.cell(i, "miss"), "");
      continue;
    }
    const double h = decisions.num(i, "h_star");
    const double ae = decisions.num(i, "aim_e"), an = decisions.num(i, "aim_n");
    if (std::abs(least) >= 1e-3) {
      EXPECT_NEAR(h, first, 2e-4) << "t = " << p.t;
    }
    double pe = 0, pn = 0;
    p.at(h, pe, pn);
    EXPECT_NEAR(ae, pe, 2e-5) << "the aim lies on the path, t = " << p.t;
    EXPECT_NEAR(an, pn, 2e-5) << "the aim lies on the path, t = " << p.t;
    EXPECT_NEAR(std::hypot(ae, an + 30), 10 * h, 1e-4) << "reached just in time, t = " << p.t;
    double te = 0, tn = 0;
    if (truth.at(p.t + h, te, tn)) {
      EXPECT_NEAR(decisions.num(i, "miss"), std::hypot(te - ae, tn - an), 2e-5) << p.t;
      misses.push_back(decisions.num(i, "miss"));
    } else {
      EXPECT_EQ(decisions.cell(i, "miss"), "") << "no truth after the log, t = " << p.t;
    }
    ++per_source[decisions.cell(i, "source")];
  }
  EXPECT_LT(edge, paths.size() / 50);
  ASSERT_GT(reachable_here, 10u);
  ASSERT_LT(reachable_here + edge, paths.size());  // both kinds of decision occur

  const Csv summary = parse_csv(slurp(work_ / "rep/summary.csv"));
  const std::vector<std::string> tail(summary.header.end() - 6, summary.header.end());
  EXPECT_EQ(tail, (std::vector<std::string>{"intercept_decisions", "intercept_reachable",
                                            "miss_count", "miss_mean", "miss_median", "miss_p95"}));
  EXPECT_EQ(summary.num(0, "intercept_decisions"), double(paths.size()));
  EXPECT_EQ(summary.num(0, "intercept_reachable"), double(reachable));
  EXPECT_EQ(summary.num(0, "miss_count"), double(misses.size()));
  EXPECT_NEAR(summary.num(0, "miss_median"), percentile_here(misses, 50), 2e-6);
  EXPECT_NEAR(summary.num(0, "miss_p95"), percentile_here(misses, 95), 2e-6);
  for (double m : misses)
    ASSERT_TRUE(std::isfinite(m));

  const Csv by_source = parse_csv(slurp(work_ / "rep/interception_by_source.csv"));
  double total = 0;
  for (std::size_t i = 0; i < by_source.rows.size(); ++i) {
    EXPECT_EQ(by_source.num(i, "reachable"), per_source[by_source.cell(i, "source")]);
    total += by_source.num(i, "reachable");
  }
  EXPECT_EQ(total, double(reachable));

  // The same interceptor standing still in a log of its own: the same aims.
  spit(work_ / "still.csv", "t,pe,pn\n0,0,-30\n100,0,-30\n");
  const Result logged = run(kReport, {run_dir, "-o", "logged", "--no-plots", "--interceptor-log",
                                      "still.csv", "--interceptor-speed", "10"});
  ASSERT_EQ(logged.code, 0) << logged;
  EXPECT_EQ(slurp(work_ / "logged/interception.csv"), slurp(work_ / "rep/interception.csv"));
}

TEST_F(ReportTool, BadInterceptorSettingsAreOneLineAndLeaveNothing) {
  const std::string run_dir = simulate_and_filter("eight", kEight);
  const auto settings_error = [&](const std::vector<std::string>& extra, const std::string& piece) {
    std::vector<std::string> args = {run_dir, "-o", "rep"};
    args.insert(args.end(), extra.begin(), extra.end());
    const Result r = run(kReport, args);
    EXPECT_EQ(r.code, 2) << r;
    EXPECT_EQ(r.err.rfind("tsp-report: error: ", 0), 0u) << r;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r;
    EXPECT_NE(r.err.find(piece), std::string::npos) << r;
    EXPECT_FALSE(fs::exists(work_ / "rep")) << "output left behind";
  };
  settings_error({"--interceptor", "1", "--interceptor-speed", "10"},
                 "--interceptor: expected 2 comma-separated numbers, got '1'");
  settings_error({"--interceptor", "0,x", "--interceptor-speed", "10"}, "'x' is not a number");
  settings_error({"--interceptor", "0,-30", "--interceptor-speed", "-1"},
                 "--interceptor-speed: expected a positive finite speed [m/s], got -1");
  settings_error({"--interceptor", "0,-30", "--interceptor-speed", "0"}, "got 0");
  settings_error({"--interceptor", "0,-30"}, "needs --interceptor-speed");
  settings_error({"--interceptor-speed", "10"}, "needs --interceptor E,N or --interceptor-log");
  settings_error({"--from-t", "nan"}, "--from-t: expected a finite time");

  // The run's decisions span 0.5..20 s; a log from 5 s on does not cover them.
  spit(work_ / "late.csv", "t,pe,pn\n5,0,-30\n100,0,-30\n");
  expect_error(run(kReport, {run_dir, "-o", "rep", "--interceptor-log", "late.csv",
                             "--interceptor-speed", "10"}),
               "late.csv: covers 5..100 s, but run 'eight' decides from", "rep");
  expect_error(run(kReport, {run_dir, "-o", "rep", "--interceptor-log", "gone.csv",
                             "--interceptor-speed", "10"}),
               "gone.csv", "rep");
  expect_error(run(kReport, {run_dir, "-o", "rep", "--from-t", "500"}),
               "--from-t 500 s leaves no row to score", "rep");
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
