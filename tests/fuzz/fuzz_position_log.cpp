// The position-log reader through the door every tool uses (parse_log):
// format recognition, then the CSV of the data contract, TUM, EuRoC (and
// ULog, fuzzed on its own in fuzz_ulog.cpp), with the delimiter and the
// time unit given as well as detected. An accepted log must keep the
// promises of core/measurement.hpp and position_log_reader.hpp.

#include <cmath>
#include <iterator>
#include <string>

#include "fuzz_support.hpp"
#include "io/log_formats.hpp"

namespace {

using tsp::fuzz::expect;

void check_log(const tsp::PositionLog& log) {
  const std::size_t n = log.rows.size();
  expect(n > 0, "a log with no rows");
  expect(log.line.size() == n, "one source line per row");
  expect(log.truth.empty() || log.truth.size() == n, "one truth per row");
  expect(log.up.empty() || log.up.size() == n, "one pu per row");
  for (std::size_t i = 0; i < n; ++i) {
    const tsp::Measurement& m = log.rows[i];
    expect(std::isfinite(m.t), "a finite time");
    expect(i == 0 || m.t > log.rows[i - 1].t, "strictly increasing times");
    if (m.has_position) expect(m.z.allFinite(), "a finite position");
    if (m.has_noise) {
      expect(m.R.allFinite() && m.R(0, 1) == m.R(1, 0), "a finite symmetric covariance");
      expect(m.R(0, 0) > 0 && m.R(0, 0) * m.R(1, 1) - m.R(0, 1) * m.R(1, 0) > 0,
             "a positive definite covariance");
    }
  }
}

void read(std::string_view text, const tsp::LogReadOptions& options) {
  tsp::fuzz::allow_input_errors([&] { check_log(tsp::parse_log(text, "log.csv", options)); });
}

// The options a tool may be given besides auto; an input is read with auto
// and with one of these, chosen by its length (cheap, and a mutation that
// changes the length tries another).
const tsp::LogReadOptions kGiven[] = {
    {.format = "csv", .delimiter = "comma"},
    {.format = "csv", .delimiter = "tab"},
    {.format = "csv", .delimiter = "semicolon"},
    {.format = "csv", .delimiter = "space"},
    {.format = "tum"},
    {.format = "euroc"},
    {.time = {.scale = "ns"}},
    {.time = {.scale = "ms"}},
    {.columns = {.ignore_unknown = true}, .time = {.start = 1.0, .end = 1e6}},
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text = tsp::fuzz::text_of(data, size);
  // ROS bags go through their own libraries (and a temporary file): not this reader.
  if (tsp::Rosbag1Format().recognises(text) || tsp::Rosbag2Format().recognises(text)) return 0;
  read(text, {});
  try {
    read(text, kGiven[size % std::size(kGiven)]);
  } catch (const tsp::ConfigError&) {
    // A unit given that the format's own contradicts (EuRoC's ns): documented.
  }
  return 0;
}
