#include "evaluation/run_input.hpp"

#include <utility>

#include "core/error.hpp"
#include "evaluation/truth_file.hpp"
#include "io/log_formats.hpp"

namespace fs = std::filesystem;

namespace tsp::eval {

RunInput load_run(const fs::path& dir, const std::string& log_path,
                  const std::optional<TimedPath>& truth_file, const std::string& truth_path,
                  const std::string& name, std::string& truth_source,
                  const LogReadOptions& truth_reading) {
  RunInput in;
  in.files = read_run_tables(dir);
  if (!fs::exists(log_path))
    throw InputError(log_path, 0, 0,
                     "the log named by " + (dir / kSummaryFile).string() +
                         " is not there (run tsp-report from where tsp-filter ran)");
  const FilterConfig config = read_run_config(dir);
  PositionLog log = read_log(log_path, config.read_options());
  in.name = name;
  in.measurements = std::move(log.rows);  // not copied: 72 bytes a row
  for (Measurement& m : in.measurements)
    if (!m.has_noise) m.R = config.settings.R;
  if (truth_file && truth_file->geodetic) {
    // Degrees mean nothing against the track's metres but in the log's frame.
    if (log.geodetic_origin.size() != 3)
      throw InputError(truth_path, 0, 0,
                       "truth in latitude and longitude, but the log " + log_path +
                           " is in metres: no shared origin to place it by; give the truth in "
                           "the log's local metres");
    const std::vector<double>& o = log.geodetic_origin;
    LogReadOptions around = truth_reading;
    around.columns.origin = GeodeticOrigin{o[0], o[1], o[2], true};
    in.truth = read_truth_file(truth_path, around);
    truth_source = truth_path + " (lat, lon around the log's origin)";
  } else if (truth_file) {
    in.truth = *truth_file;
    truth_source = truth_path;
  } else if (log.has_truth()) {
    in.truth.t.reserve(log.truth.size());
    in.truth.p.reserve(log.truth.size());
    for (std::size_t i = 0; i < in.measurements.size(); ++i)
      if (log.truth[i].allFinite()) {
        in.truth.t.push_back(in.measurements[i].t);
        in.truth.p.push_back(log.truth[i]);
      }
    truth_source = log_path + " (truth_pe, truth_pn)";
  }
  return in;
}

TimedPath read_interceptor_log(const std::string& path) {
  const PositionLog log = read_log(path);
  // Its own first fix is no origin shared with the runs: refused, not misplaced.
  if (!log.geodetic_origin.empty())
    throw InputError(path, 0, 0,
                     "an interceptor log in latitude and longitude is not placed in the runs' "
                     "frame; give it in their local east-north-up metres");
  TimedPath positions;
  for (const Measurement& m : log.rows)
    if (m.has_position) {
      positions.t.push_back(m.t);
      positions.p.push_back(m.z);
    }
  if (positions.t.empty())
    throw InputError(path, 0, 0, "no interceptor position (every row is a gap)");
  return positions;
}

std::string run_name(const fs::path& dir, std::set<std::string>& taken) {
  std::string base = fs::absolute(dir).lexically_normal().filename().string();
  if (base.empty()) base = fs::absolute(dir).lexically_normal().parent_path().filename().string();
  for (char& c : base)
    if (c == ',' || c == '"' || c == '\n') c = '_';
  std::string name = base;
  for (int k = 2; taken.count(name); ++k)
    name = base + "-" + std::to_string(k);
  taken.insert(name);
  return name;
}

}  // namespace tsp::eval
