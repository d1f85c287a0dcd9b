#include "filter/process_noise.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "filter/model_bank.hpp"
#include "filter/track_point.hpp"

namespace tsp {

namespace {

// The rows a pass runs over: the whole log, or kMatchBlocks blocks.
struct Block {
  std::size_t begin, end;
};

std::vector<Block> match_blocks(std::size_t rows) {
  if (rows <= kMatchRows) return {{0, rows}};
  std::vector<Block> blocks;
  const std::size_t length = kMatchRows / kMatchBlocks;
  for (std::size_t b = 0; b < kMatchBlocks; ++b) {
    const std::size_t begin = b * (rows - length) / (kMatchBlocks - 1);
    blocks.push_back({begin, begin + length});
  }
  return blocks;
}

// One filter pass per block with the value q: the median of the updates' NIS.
class NisMedian {
 public:
  NisMedian(const PositionLog& log, const ResolvedSettings& rs)
      : log_(log), rs_(rs), blocks_(match_blocks(log.rows.size())) {}

  double operator()(double q) {
    ++passes;
    apply_process_noise(rs_.settings, q);
    const NoiseModel<double> noise = NoiseModel<double>::from(rs_.settings);
    nis_.clear();
    for (const Block& b : blocks_) {
      with_tracker(rs_, noise, [&](auto& tracker) {
        for (std::size_t i = b.begin; i < b.end; ++i) {
          const TrackPoint<double>& p = tracker.step(log_.rows[i]);
          if ((p.status == TrackStatus::Updated || p.status == TrackStatus::Gated) &&
              std::isfinite(p.nis))
            nis_.push_back(p.nis);
        }
      });
    }
    innovations = nis_.size();
    if (nis_.empty()) return 0;
    const auto mid = nis_.begin() + static_cast<std::ptrdiff_t>(nis_.size() / 2);
    std::nth_element(nis_.begin(), mid, nis_.end());
    return *mid;
  }

  int passes = 0;
  std::size_t innovations = 0;

 private:
  const PositionLog& log_;
  ResolvedSettings rs_;
  std::vector<Block> blocks_;
  std::vector<double> nis_;
};

}  // namespace

void apply_process_noise(FilterSettings& s, double q) {
  if (s.model == FilterModel::Circle)
    s.Q = Mat2::Identity() * q;
  else
    s.q_accel = q;
}

ProcessNoiseMatch match_process_noise(const PositionLog& log, const ResolvedSettings& rs) {
  NisMedian median(log, rs);
  ProcessNoiseMatch out;
  // f(u) = ln median NIS(e^u) - ln(2 ln 2): decreasing in u = ln q.
  const auto f = [&](double u, double& nis) {
    nis = median(std::exp(u));
    return nis > 0 ? std::log(nis / kChiSquare2Median) : -HUGE_VAL;
  };
  const double lo = std::log(kMinMatchedQ), hi = std::log(kMaxMatchedQ);
  const double decade = std::log(10.0);
  // From q = 1 whatever the settings say: the match of a log is one number
  // (a config.toml that gives the match replays the same run).
  double a = 0, nis_a = 0;
  double fa = f(a, nis_a);
  if (median.innovations < kMinMatchInnovations) return out;
  out.ok = true;
  out.innovations = median.innovations;
  const auto finish = [&](double u, double nis, int bound) {
    out.q = std::exp(u);
    out.median_nis = nis;
    out.at_bound = bound;
    out.passes = median.passes;
    return out;
  };
  if (fa == 0) return finish(a, nis_a, 0);

  // Bracket the root a decade at a time, towards where f changes sign.
  const double step = fa > 0 ? decade : -decade;
  double b = a, fb = fa, nis_b = nis_a;
  while (fb * fa > 0) {
    a = b, fa = fb, nis_a = nis_b;
    if ((step > 0 && a >= hi) || (step < 0 && a <= lo)) return finish(a, nis_a, step > 0 ? 1 : -1);
    b = std::clamp(a + step, lo, hi);
    fb = f(b, nis_b);
  }

  // Illinois (regula falsi that halves the retained end's value): the
  // median NIS to 1%, or q to 1%; about five passes from a decade.
  int side = 0;
  double u = b, fu = fb, nis_u = nis_b;
  for (int k = 0; k < 40 && std::fabs(fu) > 0.01 && std::fabs(b - a) > 0.01; ++k) {
    u = (a * fb - b * fa) / (fb - fa);
    fu = f(u, nis_u);
    if (fu * fb > 0) {
      b = u, fb = fu;
      if (side == -1) fa *= 0.5;
      side = -1;
    } else {
      a = u, fa = fu;
      if (side == 1) fb *= 0.5;
      side = 1;
    }
  }
  return finish(u, nis_u, 0);
}

}  // namespace tsp
