#include "prediction/ledger.hpp"

#include <algorithm>
#include <cmath>

#include "core/interpolation.hpp"
#include "prediction/centered_fit.hpp"

namespace tsp {

namespace {

// Predictions are scored against the measurements smoothed over this much on
// either side of their time (a quadratic through about 20 of them at 20 Hz):
// the reference's noise is a tenth of a measurement's, so that the record
// sees the prediction's error and not the measurement's.
constexpr double kReferenceHalf = 0.5;

// Columns: along and across the direction of travel `h` (unit).
Mat2 frame(const Vec2& h) {
  Mat2 F;
  F << h.x(), -h.y(), h.y(), h.x();
  return F;
}

// The nearest symmetric matrix with eigenvalues at least `floor`, in
// closed form (the eigen solver was a seventh of a whole run).
Mat2 at_least(const Mat2& M, double floor) {
  const double a = M(0, 0), b = 0.5 * (M(0, 1) + M(1, 0)), c = M(1, 1);
  const double mid = 0.5 * (a + c), half = std::hypot(0.5 * (a - c), b);
  const double l1 = mid + half, l2 = mid - half;
  Mat2 S;
  S << a, b, b, c;
  if (l2 >= floor) return S;
  // The eigenvector of l1: (b, l1 - a), or an axis when b is 0.
  Vec2 v = b != 0.0 ? Vec2(b, l1 - a) : (a >= c ? Vec2(1, 0) : Vec2(0, 1));
  v.normalize();
  const Mat2 vv = v * v.transpose();
  return std::max(l1, floor) * vv + std::max(l2, floor) * (Mat2::Identity() - vv);
}

// Lower Cholesky factor of a covariance, kept positive definite.
Mat2 chol(const Mat2& M) {
  const double floor = 1e-9 + 1e-9 * M.trace();
  const double det = M(0, 0) * M(1, 1) - M(0, 1) * M(1, 0);
  const Mat2 A = M(0, 0) > floor && det > floor * M.trace() ? M : at_least(M, floor);
  const double l00 = std::sqrt(A(0, 0));
  const double l10 = A(1, 0) / l00;
  Mat2 L;
  L << l00, 0, l10, std::sqrt(std::max(A(1, 1) - l10 * l10, 1e-18));
  return L;
}

// The inverse of a lower triangular 2x2.
Mat2 lower_inverse(const Mat2& L) {
  Mat2 Li;
  Li << 1 / L(0, 0), 0, -L(1, 0) / (L(0, 0) * L(1, 1)), 1 / L(1, 1);
  return Li;
}

}  // namespace

PredictionLedger::PredictionLedger(std::vector<double> horizons, double memory)
    : horizons_(std::move(horizons)), decay_(1.0 - 1.0 / std::max(memory, 1.0)) {
  for (std::size_t s = 0; s < kSources; ++s) {
    pending_[s].resize(horizons_.size());
    stats_[s].resize(horizons_.size());
  }
}

bool PredictionLedger::record(PredictorKind source, std::size_t k, double t,
                              const ModelPrediction& m, const Mat2& P, bool calibrate) {
  Stats& st = stats_[static_cast<std::size_t>(source)][k];
  if (t < st.t_recorded + min_spacing) return false;
  st.t_recorded = t;
  pending_[static_cast<std::size_t>(source)][k].push_back(
      {t + horizons_[k], m.x, m.heading, P, m.P, calibrate});
  return true;
}

void PredictionLedger::score(Stats& st, const Pending& p, const Vec2& z, const Mat2& R) {
  const Vec2 d = p.x - z;
  st.w = decay_ * st.w + 1;
  st.se = decay_ * st.se + d.squaredNorm();
  if (!p.calibrate) return;
  // The error whitened by the model's covariance in the frame of travel:
  // what is left is how far the model is off, which varies less along the
  // path than the errors do (the model knows the turns, the phase, the gaps).
  const Mat2 F = frame(p.heading);
  const Mat2 L = chol(F.transpose() * p.model * F);
  const Mat2 Li = lower_inverse(L);
  const Vec2 e = Li * (F.transpose() * d);
  const Mat2 r = Li * (F.transpose() * R * F) * Li.transpose();  // L^-1 R L^-T
  st.S = decay_ * st.S + e * e.transpose();
  st.R = decay_ * st.R + 0.5 * (r + r.transpose());
  // Inside the 95% ellipse of chi2(2) or not: the coverage factor moves so
  // that 5% fall outside. Where the measurement's noise dominates the test
  // says little about the covariance: the step is its share of the two.
  constexpr double kChi2_95 = 5.991464547107979;
  const Mat2 S = p.P + R;
  const double det = S(0, 0) * S(1, 1) - S(0, 1) * S(1, 0);
  if (det > 0) {
    const double d2 =
        (S(1, 1) * d.x() * d.x() - 2 * S(0, 1) * d.x() * d.y() + S(0, 0) * d.y() * d.y()) / det;
    const double share = p.P.trace() / (p.P.trace() + R.trace());
    st.log_cover += share * coverage_rate * ((d2 > kChi2_95 ? 1.0 : 0.0) - 0.05);
  }
}

void PredictionLedger::measure(double t, const Vec2& z, const Mat2& R_given, bool own_noise) {
  noise_.add(t, z);
  const Mat2 R = own_noise || !noise_.ready() ? R_given : noise_.covariance();
  trace_R_ = R.trace();
  raw_.push_back({t, z, R});
  // The measurements a smoothing half-window old have their neighbours on
  // both sides now: their smoothed positions join the reference. The window
  // slides along in running sums.
  while (next_smooth_ <= raw_.last() && raw_.at(next_smooth_).t <= t - kReferenceHalf) {
    const Raw& c = raw_.at(next_smooth_);
    if (++ref_steps_ >= 64) {  // now and then summed afresh, against rounding
      ref_sums_.rebase(c.t);
      for (std::size_t i = ref_lo_; i < ref_end_; ++i)
        ref_sums_.add(raw_.at(i).t, raw_.at(i).z);
      ref_steps_ = 0;
    }
    while (ref_end_ <= raw_.last() && raw_.at(ref_end_).t <= c.t + kReferenceHalf) {
      ref_sums_.add(raw_.at(ref_end_).t, raw_.at(ref_end_).z);
      ++ref_end_;
    }
    while (ref_lo_ < ref_end_ && raw_.at(ref_lo_).t < c.t - kReferenceHalf) {
      ref_sums_.remove(raw_.at(ref_lo_).t, raw_.at(ref_lo_).z);
      ++ref_lo_;
    }
    const QuadraticFit f = ref_sums_.solve(c.t, 2, QuadraticSums::Inverse::First);
    if (f.ok && f.samples >= 5) reference_.push_back({c.t, f.b[0], c.R * f.variance_factor()});
    ++next_smooth_;
  }
  while (raw_.size() > 1 && raw_.first() < ref_lo_)
    raw_.pop_front();
  while (reference_.size() > 2 && reference_.at(reference_.first() + 1).t < t - 3 * kReferenceHalf)
    reference_.pop_front();
  if (reference_.size() < 2) return;
  const Ref& newest = reference_.back();
  for (std::size_t s = 0; s < kSources; ++s)
    for (std::size_t k = 0; k < horizons_.size(); ++k) {
      std::deque<Pending>& q = pending_[s][k];
      while (!q.empty() && q.front().t_target <= newest.t) {
        const Pending& p = q.front();
        // The reference on either side of the prediction's time: the first
        // at or after it, by bisection of the ring (a std::deque's
        // iterators were a third of the ledger's time).
        std::size_t after = reference_.first(), end = reference_.last() + 1;
        for (std::size_t hi = end; after < hi;) {
          const std::size_t mid = after + (hi - after) / 2;
          if (reference_.at(mid).t < p.t_target)
            after = mid + 1;
          else
            hi = mid;
        }
        if (after != reference_.first() && after != end) {
          const Ref& a = reference_.at(after - 1);
          const Ref& b = reference_.at(after);
          if (b.t - a.t <= max_interval)
            score(stats_[s][k], p, interpolate(a.t, a.z, b.t, b.z, p.t_target),
                  interpolate(a.t, a.R, b.t, b.R, p.t_target));
        } else if (after != end && reference_.at(after).t == p.t_target) {
          score(stats_[s][k], p, reference_.at(after).z, reference_.at(after).R);
        }
        q.pop_front();
      }
    }
}

double PredictionLedger::mse(PredictorKind source, std::size_t k) const {
  const Stats& st = stats(source, k);
  return st.w > 0 ? st.se / st.w : 0.0;
}

Mat2 PredictionLedger::calibrated(PredictorKind source, std::size_t k,
                                  const ModelPrediction& m) const {
  const Stats& st = stats(source, k);
  if (!(st.w > 0)) return m.P;
  const Mat2 F = frame(m.heading);
  const Mat2 L = chol(F.transpose() * m.P * F);
  // How far the model is off, less the measurements' share; never below a
  // hundredth of it (a run of lucky predictions is not certainty); blended
  // with "not off at all" as if that were `prior_weight` scored errors.
  const Mat2 off = at_least((st.S - st.R) / st.w, 1e-2);
  const Mat2 blend = (st.w * off + prior_weight * Mat2::Identity()) / (st.w + prior_weight);
  return std::exp(st.log_cover) * (F * L * blend * L.transpose() * F.transpose());
}

double PredictionLedger::expected_mse(PredictorKind source, std::size_t k,
                                      const ModelPrediction& m) const {
  const Stats& st = stats(source, k);
  const double model = m.P.trace() + trace_R_;
  return (st.se + prior_weight * model) / (st.w + prior_weight);
}

}  // namespace tsp
