#pragma once
// Logs for filter tests, made in memory.

#include <cmath>

#include "core/measurement.hpp"
#include "simulate/scenario.hpp"

namespace tsp::testing {

/// A simulated scenario as a PositionLog with truth.
inline PositionLog to_log(const std::vector<sim::Sample>& samples) {
  PositionLog log;
  log.path = "simulated";
  for (const sim::Sample& s : samples) {
    Measurement m;
    m.t = s.t;
    m.has_position = s.detected;
    if (s.detected) m.z = s.z;
    log.rows.push_back(m);
    log.truth.push_back(s.truth);
    log.line.push_back(log.rows.size());
  }
  return log;
}

inline PositionLog simulated_log(const sim::Scenario& s) {
  return to_log(sim::simulate(s));
}

/// A noiseless straight line from p0 at velocity v, at `rate` Hz.
inline PositionLog line_log(Vec2 p0, Vec2 v, double rate, double duration) {
  PositionLog log;
  log.path = "line";
  for (int k = 0; k <= static_cast<int>(duration * rate); ++k) {
    Measurement m;
    m.t = k / rate;
    m.z = p0 + v * m.t;
    log.rows.push_back(m);
    log.truth.push_back(m.z);
    log.line.push_back(log.rows.size());
  }
  return log;
}

/// The figure of eight of the filter tests: 20 m, 4.5 m/s, 20 Hz, 0.5 m noise, 120 s.
inline sim::Scenario noisy_eight() {
  sim::Scenario sc;
  sc.shape = sim::Shape::Gerono;
  sc.size = 20;
  sc.speed = 4.5;
  sc.rate = 20;
  sc.sigma = 0.5;
  sc.duration = 120;
  sc.seed = 5;
  return sc;
}

/// A noiseless circle: centre c, radius r, signed rate w [rad/s], at `rate` Hz.
inline PositionLog circle_log(Vec2 c, double r, double w, double rate, double duration) {
  PositionLog log;
  log.path = "circle";
  for (int k = 0; k <= static_cast<int>(duration * rate); ++k) {
    Measurement m;
    m.t = k / rate;
    m.z = c + r * Vec2(std::cos(0.4 + w * m.t), std::sin(0.4 + w * m.t));
    log.rows.push_back(m);
    log.truth.push_back(m.z);
    log.line.push_back(log.rows.size());
  }
  return log;
}

}  // namespace tsp::testing
