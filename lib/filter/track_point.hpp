#pragma once
// What passes between the Tracker (tracker.hpp), its state models (the
// paper's circle_model.hpp, the model bank's model_bank.hpp) and the run
// folder: the noise they assume, the settings resolved against a log, one
// output row, and the counts over a run.

#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "core/measurement.hpp"
#include "filter/ekf.hpp"
#include "filter/measurement_noise.hpp"
#include "filter/process_noise.hpp"
#include "filter/settings.hpp"
#include "filter/track_status.hpp"
#include "models/circle_fit.hpp"

namespace tsp {

/// The noise the filter assumes; a separate type so tuning can make it Jets.
template <typename T>
struct NoiseModel {
  Mat2T<T> Q, R, P0;  ///< P0 zero: use the first fix's R
  T q_accel = T(5);   ///< model bank: acceleration PSD [m^2/s^3]
  T q_turn = T(0.1);  ///< ctrv, imm: turn-rate PSD [rad^2/s^3]
  static NoiseModel from(const FilterSettings& s) {
    return {s.Q.cast<T>(), s.R.cast<T>(), s.P0.cast<T>(), T(s.q_accel), T(s.q_turn)};
  }
};

/// Settings resolved against a log: spans in samples, the speed source.
/// Where the R a run used came from.
enum class NoiseSource : unsigned char {
  Given,      ///< the settings' R
  Estimated,  ///< from the log's positions (estimate_noise)
  Rows,       ///< the log's own per-row noise (its R only for rows without)
  Default,    ///< auto, but too few runs of five fixes to tell: the settings' R
};
const char* to_string(NoiseSource s);

/// Where the Q (or the model bank's q-accel) a run used came from.
enum class ProcessNoiseSource : unsigned char {
  Given,    ///< the settings' value
  Matched,  ///< to the log's innovations (match_process_noise)
  Default,  ///< auto, but too few updates to tell: the settings' value
};
const char* to_string(ProcessNoiseSource s);

struct ResolvedSettings {
  /// The run's settings; with NoiseSource::Estimated, R is the estimate.
  FilterSettings settings;
  NoiseSource noise_source = NoiseSource::Given;
  NoiseEstimate noise;  ///< what the log's positions say (when estimated)
  /// With ProcessNoiseSource::Matched, Q (or q-accel) is the match.
  ProcessNoiseSource process_noise_source = ProcessNoiseSource::Given;
  ProcessNoiseMatch process_noise;  ///< what the innovations say (when matched)
  double median_dt = 0;             ///< [s] of the log's rows
  CircleFitSettings fit;            ///< for the filter's motion input
  CircleFitSettings observer;       ///< for the predictor
  bool speed_from_column = false;
  /// What resolving changed of the settings, one line each (a span longer
  /// than the log, taken over the whole log).
  std::vector<std::string> warnings;
};

/// Turns spans given in seconds into samples using the log's median row
/// interval, and checks that they make sense together; throws ConfigError.
ResolvedSettings resolve(const FilterSettings& s, const PositionLog& log);

/// One output row.
template <typename T>
struct TrackPoint {
  double t = 0;
  TrackStatus status = TrackStatus::Lost;
  ResetCause reset = ResetCause::None;
  Belief<T> belief;  ///< position after this row (prior for Predicted/Gated)
  Vec2T<T> innovation = Vec2T<T>::Constant(T(std::numeric_limits<double>::quiet_NaN()));
  Mat2T<T> S = Mat2T<T>::Zero();  ///< innovation covariance
  T nis = T(std::numeric_limits<double>::quiet_NaN());
  /// The NIS gate's test ratio, nis / the threshold it was judged by (> 1:
  /// rejected); NaN without a NIS gate or a NIS.
  T gate_ratio = T(std::numeric_limits<double>::quiet_NaN());
  GateKind gate = GateKind::None;  ///< the gate that rejected this row's fix
  /// circle: the input fitted after this row; the model bank: the motion of
  /// its state in the same terms (speed, heading, turn rate, the centre and
  /// radius of the arc when it turns).
  MotionInput<T> model;
  FilterModel filter = FilterModel::Circle;  ///< which model made the row
  /// imm: the probabilities of the CV and CT modes after this row; else NaN.
  Vec2T<T> modes = Vec2T<T>::Constant(T(std::numeric_limits<double>::quiet_NaN()));
};

/// Counts over a run.
struct TrackStats {
  std::size_t rows = 0, updated = 0, predicted = 0, gated = 0, lost = 0;
  std::size_t resets_first = 0, resets_gap = 0, resets_gated = 0, resets_numerical = 0;
  /// Fixes each gate rejected (the rows whose `gate` names it).
  std::size_t rejected_nis = 0, rejected_speed = 0, rejected_fence = 0;
  std::size_t circle = 0, straight = 0, still = 0;  ///< circle: model used per propagation
  /// The model bank's propagations: by the cv and ctrv models, and for imm
  /// by its more probable mode after the step (cv or ct).
  std::size_t cv = 0, ct = 0, ctrv = 0;
};

}  // namespace tsp
