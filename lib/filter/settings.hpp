#pragma once
// Every setting of a filter run, with the defaults a user gets.

#include <string>
#include <vector>

#include "core/measurement.hpp"
#include "filter/gate.hpp"
#include "models/circle_fit.hpp"

namespace tsp {

/// Which positions fill the rotation fit of the filter's motion input
/// (METHOD.md item 4).
enum class FitSource : unsigned char {
  Measurements,  ///< raw observations (the paper's estimation section); smooth to tune
  Filtered,      ///< the filter's own estimates (feeds its errors back)
};

/// Where Va comes from (METHOD.md item 5).
enum class SpeedSource : unsigned char {
  Auto,    ///< the log's speed column when it has one, else the fit
  Fit,     ///< mean arc length over time in the fit window
  Column,  ///< the log's speed column (an error without one)
};

/// The state model the filter runs: the paper's (circular motion about a
/// fitted centre) or one of the model bank (lib/filter/models).
enum class FilterModel : unsigned char {
  Circle,  ///< the paper: x = [pe, pn], input from the rotation fit (eq. 3-18)
  Cv,      ///< constant velocity, linear KF on [pe, pn, ve, vn]
  Ctrv,    ///< constant turn rate and velocity, EKF on [pe, pn, v, psi, omega]
  Imm,     ///< interacting multiple model over CV and a coordinated turn
};

/// "circle", "cv", "ctrv", "imm".
const char* to_string(FilterModel m);
/// The inverse of to_string; throws ConfigError naming `model` otherwise.
FilterModel parse_filter_model(const std::string& name);

/// A length given either in samples or in seconds ("10" or "0.5s"); the
/// run turns seconds into samples with the log's median sample interval.
struct SampleSpan {
  double value = 10;
  bool seconds = false;
  /// Samples at a median interval of `dt` seconds (at least `min`).
  int samples(double dt, int min = 1) const;
  std::string str() const;
  /// Parses "12", "0.5s"; throws ConfigError naming `key` on anything else.
  static SampleSpan parse(const std::string& text, const std::string& key);
};

struct FilterSettings {
  // The state model; circle is the paper's filter, the others the model bank.
  FilterModel model = FilterModel::Circle;
  /// imm: probability of staying in a mode over one second (Markov chain in
  /// continuous time, scaled to each step's dt); in (0.5, 1).
  double imm_stay = 0.95;

  // Noise (the quantities tsp-tune estimates).
  Mat2 Q = Mat2::Identity() * 1.0;   ///< process noise PSD of xi (eq. 9) [m^2/s]
  Mat2 R = Mat2::Identity() * 0.25;  ///< measurement noise when a row has none [m^2]
  /// R estimated from the log's own positions when its rows carry no noise
  /// (`--sigma auto`, measurement-noise = "auto"; measurement_noise.hpp),
  /// else R as given. 0.25 I was off by 2.8x on the racing laps' 0.09.
  bool noise_from_log = true;
  /// Q (circle) or q-accel (the model bank) matched to the log's own
  /// innovations (`--q auto`, process-noise = "auto"; process_noise.hpp),
  /// else as given. No one value suits slow and fast flights: the real
  /// racing laps want q = 1 m^2/s, EuRoC's slow flight 0.1.
  bool process_noise_from_log = true;
  Mat2 P0 = Mat2::Zero();  ///< initial covariance; zero: the first fix's R
  /// cv, ctrv, imm: PSD of the white acceleration noise [m^2/s^3] (per axis
  /// for cv and imm, along the track for ctrv). 5: the smallest of 1, 2, 5,
  /// 10 with which CV and the IMM stay below the raw error on the real
  /// racing laps (README, "Model bank"); 1 suits the slow simulated eights.
  double q_accel = 5.0;
  /// ctrv, imm: PSD of the white noise on the turn rate's derivative [rad^2/s^3].
  double q_turn = 0.1;

  // Motion input fit (eq. 4-8).
  SampleSpan fit_window{2.0, true};  ///< positions the fit spans (>= 2 baselines + 1)
  SampleSpan baseline{0.5, true};    ///< span of one difference (1 sample = the paper)
  int min_pairs = 0;                 ///< pairs before the circle is used; 0 = full window
  double min_turn_rate = 1e-3;       ///< [rad/s] below: straight (METHOD.md item 2)
  HeadingFrom heading = HeadingFrom::Window;
  FitSource fit_source = FitSource::Measurements;
  SpeedSource speed_source = SpeedSource::Auto;

  // Robustness.
  double max_gap = 3.0;    ///< [s] without a fix: the track is lost; a fix then restarts it
  GateSettings gate;       ///< the NIS, speed and fence gates (gate.hpp); the NIS gate on
  double max_gated = 1.0;  ///< [s] of consecutive rejections before a restart

  // Prediction (eq. 19-21).
  SampleSpan observation_window{2.0, true};  ///< filtered states the predictor fits (eq. 19)
  SampleSpan predictor_baseline{0.5, true};  ///< difference span of the predictor's fit
  std::vector<double> horizons{0.5, 1.0, 2.0, 3.0};  ///< [s]
  int predict_every = 1;                             ///< predict at every n-th updated state
  /// "paper", "cv", "ct", "lap" or "auto" (lib/prediction/prediction.hpp).
  std::string predictor = "auto";
  double lap_radius = 2.0;   ///< [m] an earlier lap matches within this
  int lap_passages = 4;      ///< earlier laps combined
  double lap_memory = 3600;  ///< [s] of track the lap predictor keeps

  /// Throws ConfigError naming the first setting out of range.
  void validate() const;
};

/// The paper taken literally: differences one sample apart (eq. 5), the
/// heading from the last difference (eq. 8), the fit on raw measurements.
FilterSettings paper_settings();

}  // namespace tsp
