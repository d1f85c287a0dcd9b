// Real trajectories recorded by others (../shared/data/real, see its
// SOURCES.md), with noise added and the clean values kept as truth. Skipped
// when the folder is absent.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "../support/test_paths.hpp"
#include "filter/tracker.hpp"
#include "io/position_log_reader.hpp"

namespace tsp {
namespace {

const std::string kReal = TSP_REAL_DATA_DIR;

// Keeps the clean positions as truth and adds N(0, sigma^2 I) to them.
void add_noise(PositionLog& log, double sigma, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, sigma);
  log.truth.clear();
  for (Measurement& m : log.rows) {
    log.truth.push_back(m.z);
    m.z += Vec2(n(rng), n(rng));
  }
}

double ratio_filtered_to_raw(const PositionLog& log, const FilterSettings& s) {
  Tracker<double> tracker(resolve(s, log), NoiseModel<double>::from(s));
  double se = 0, sr = 0;
  for (std::size_t i = 0; i < log.rows.size(); ++i) {
    const TrackPoint<double>& p = tracker.step(log.rows[i]);
    if (log.rows[i].t - log.rows.front().t < 3.0) continue;  // the fit's warm-up
    se += (p.belief.x - log.truth[i]).squaredNorm();
    sr += (log.rows[i].z - log.truth[i]).squaredNorm();
  }
  return std::sqrt(se / sr);
}

// UZH-FPV indoor_forward_3: a racing quadrotor, 5-9 m/s, 10 Hz, ~6 laps.
TEST(RealData, UzhFpvRacingLapsAreFilteredBelowRawNoise) {
  const std::string path = kReal + "/uzh-fpv/indoor_forward_3.csv";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " absent";
  // timestamp,tx,ty,tz,qx,qy,qz,qw: map three columns, skip the rest.
  const ColumnMap columns{.t = "timestamp", .pe = "tx", .pn = "ty", .ignore_unknown = true};
  PositionLog log = read_position_log(path, columns);
  ASSERT_GT(log.rows.size(), 400u);
  add_noise(log, 0.3, 1);
  FilterSettings s;
  s.R = Mat2::Identity() * 0.09;  // the noise we added
  const double ratio = ratio_filtered_to_raw(log, s);
  RecordProperty("filtered_to_raw", std::to_string(ratio));
  EXPECT_LT(ratio, 0.9);
}

// EuRoC V1_02: Vicon truth of a looping indoor flight at 200 Hz; the
// header is a comment line, so it is read here rather than by the log reader.
TEST(RealData, EurocLoopsAreFilteredWellBelowRawNoise) {
  const std::string path = kReal + "/euroc/V102_groundtruth.csv";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " absent";
  std::ifstream in(path);
  PositionLog log;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    std::string ns, x, y;
    std::getline(fields, ns, ',');
    std::getline(fields, x, ',');
    std::getline(fields, y, ',');
    Measurement m;
    m.t = std::stod(ns) * 1e-9;
    m.z = Vec2(std::stod(x), std::stod(y));
    log.rows.push_back(m);
  }
  ASSERT_GT(log.rows.size(), 10000u);
  add_noise(log, 0.1, 2);
  FilterSettings s;
  s.R = Mat2::Identity() * 0.01;
  const double ratio = ratio_filtered_to_raw(log, s);
  RecordProperty("filtered_to_raw", std::to_string(ratio));
  EXPECT_LT(ratio, 0.7);
}

}  // namespace
}  // namespace tsp
