#include "vision/ingest.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <opencv2/videoio.hpp>

#include "core/error.hpp"
#include "io/csv_reader.hpp"
#include "io/csv_writer.hpp"
#include "vision/input_text.hpp"

namespace tsp::vision {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr std::size_t kChunk = 1 << 16;
constexpr const char* kTooFewToEstimate =
    "too few runs of 5 consecutive detections (10 needed) to estimate the ";
// An estimated noise is kept above this [px]: a noiseless (rendered, still)
// video would otherwise give a zero covariance, which no filter can use.
constexpr double kLeastNoise = 0.01;

cv::VideoCapture open_video(const std::filesystem::path& video) {
  const std::string name = video.string();
  if (!std::filesystem::is_regular_file(video)) throw InputError(name, 0, 0, "cannot be read");
  cv::VideoCapture cap;
  try {
    cap.open(name, cv::CAP_FFMPEG);
  } catch (const cv::Exception&) {
  }
  if (!cap.isOpened()) throw InputError(name, 0, 0, "not a video OpenCV (FFmpeg) can read");
  return cap;
}

// "12.0", "12.25": seconds as a person reads them in a message.
std::string seconds(double t) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3f", t);
  std::string s = buf;
  while (s.size() > 1 && s.back() == '0' && s[s.size() - 2] != '.')
    s.pop_back();
  return s;
}

InputError not_covered(const PoseLog& log, double t_first, double t_last) {
  return InputError(log.name, 0, 0,
                    "pose log covers " + seconds(log.t_first()) + ".." + seconds(log.t_last()) +
                        " s but the video runs " + seconds(t_first) + ".." + seconds(t_last) +
                        " s");
}

}  // namespace

IngestSummary ingest(const std::filesystem::path& video, Detector& detector,
                     const FrameTiming& timing, const Projection* projection,
                     const IngestSinks& sinks) {
  const std::string name = video.string();
  cv::VideoCapture cap = open_video(video);
  IngestSummary sum;
  sum.container_fps = cap.get(cv::CAP_PROP_FPS);
  const double stated = cap.get(cv::CAP_PROP_FRAME_COUNT);
  sum.container_frames = stated > 0 ? std::size_t(stated) : 0;
  sum.time_source = !timing.times.empty() ? "timestamps" : timing.fps > 0 ? "fps" : "container";

  // Known times are checked against the pose log before any work.
  const PoseLog* pose_log = projection && projection->pose_log ? &*projection->pose_log : nullptr;
  if (pose_log && !timing.times.empty() &&
      (!interpolate(*pose_log, timing.times.front() + timing.offset) ||
       !interpolate(*pose_log, timing.times.back() + timing.offset)))
    throw not_covered(*pose_log, timing.times.front() + timing.offset,
                      timing.times.back() + timing.offset);
  bool uncovered = false;  // a frame outside the pose log: an error once the span is known

  CsvWriter det(kChunk + 256), meas(projection ? kChunk + 256 : 0);
  det.header("frame,t,u,v,size,score");
  const bool by_size = projection && projection->by_size();
  if (projection) meas.header(by_size ? "t,pe,pn,pu,r_ee,r_en,r_nn" : "t,pe,pn,r_ee,r_en,r_nn");

  // Each frame's detection (for the noise estimates) and, with a
  // projection, its camera: the target is placed once the detection noise
  // is known, which may be estimated from the whole video.
  struct Sighting {
    double t;
    std::optional<Detection> d;
    std::optional<CameraPose> pose;
  };
  std::vector<Sighting> sightings;
  const auto start = std::chrono::steady_clock::now();
  cv::Mat frame;
  double last_t = -1e300;
  while (true) {
    bool ok = false;
    try {
      ok = cap.read(frame);
    } catch (const cv::Exception& e) {
      throw InputError(name, 0, 0, "frame " + std::to_string(sum.frames) + ": " + e.err);
    }
    if (!ok || frame.empty()) break;
    const std::size_t k = sum.frames;
    if (k == 0) {
      sum.width = frame.cols;
      sum.height = frame.rows;
      if (projection && projection->camera.size != frame.size())
        throw InputError(name, 0, 0,
                         "frame size " + std::to_string(frame.cols) + "x" +
                             std::to_string(frame.rows) + " is not the calibration's " +
                             std::to_string(projection->camera.size.width) + "x" +
                             std::to_string(projection->camera.size.height));
    } else if (frame.cols != sum.width || frame.rows != sum.height) {
      throw InputError(name, 0, 0, "frame " + std::to_string(k) + " changes size");
    }
    if (!timing.times.empty() && k >= timing.times.size())
      throw InputError(
          timing.times_file, 0, 0,
          "has " + std::to_string(timing.times.size()) + " times but the video has more frames");
    double t = !timing.times.empty() ? timing.times[k]
               : timing.fps > 0      ? timing.start + double(k) / timing.fps
                                     : cap.get(cv::CAP_PROP_POS_MSEC) / 1000.0;
    t += timing.offset;
    if (!(t > last_t))
      throw InputError(name, 0, 0,
                       "frame " + std::to_string(k) + ": time " + std::to_string(t) +
                           " s does not increase (container times); give --fps or --timestamps");
    last_t = t;
    if (k == 0) sum.t_first = t;
    sum.t_last = t;

    const std::optional<Detection> d = detector.detect(frame);
    det.integer(std::int64_t(k));
    det.fixed(t, 6);
    det.fixed(d ? d->u : kNaN, 3);
    det.fixed(d ? d->v : kNaN, 3);
    det.fixed(d ? d->size : kNaN, 3);
    det.fixed(d ? d->score : kNaN, 2);
    det.end_row();
    d ? ++sum.detections : ++sum.gaps;
    std::optional<CameraPose> pose;
    if (projection) {
      pose = projection->pose;
      if (pose_log) {
        const std::optional<BodyPose> body = interpolate(*pose_log, t);
        pose = body ? std::optional(camera_pose(*body, projection->mount)) : std::nullopt;
        uncovered = uncovered || !body;
      }
    }
    sightings.push_back({t, d, pose});
    if (sinks.frame)
      sinks.frame({frame, d ? &*d : nullptr,
                   sum.container_fps > 0 ? sum.container_fps
                   : timing.fps > 0      ? timing.fps
                                         : 25.0,
                   t, pose ? &*pose : nullptr});
    ++sum.frames;
    if (det.size() > kChunk) {
      sinks.detections(det.str());
      det.clear();
    }
    if (sinks.progress && (k % 16 == 0)) sinks.progress(k, sum.container_frames);
  }
  sum.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (sum.frames == 0) throw InputError(name, 0, 0, "no frame could be decoded");
  // FFmpeg stops quietly at a cut: a container that states more frames than
  // could be decoded is truncated (1% slack for counts estimated from the
  // duration).
  const std::size_t slack = std::max<std::size_t>(2, sum.container_frames / 100);
  if (sum.container_frames > 0 && sum.frames + slack < sum.container_frames)
    throw InputError(name, 0, 0,
                     "truncated: " + std::to_string(sum.frames) + " frames decoded of " +
                         std::to_string(sum.container_frames) + " the container states");
  if (!timing.times.empty() && timing.times.size() != sum.frames)
    throw InputError(timing.times_file, 0, 0,
                     "has " + std::to_string(timing.times.size()) + " times for " +
                         std::to_string(sum.frames) + " frames");
  if (uncovered) throw not_covered(*pose_log, sum.t_first, sum.t_last);
  if (det.size()) sinks.detections(det.str());
  if (sinks.progress) sinks.progress(sum.frames, sum.frames);
  sum.full_searches = detector.full_searches();
  // A series per frame, NaN in a gap.
  const auto series = [&](double Detection::*of) {
    std::vector<double> x;
    x.reserve(sightings.size());
    for (const Sighting& s : sightings)
      x.push_back(s.d ? (*s.d).*of : kNaN);
    return x;
  };
  sum.noise_u = difference_noise(series(&Detection::u));
  sum.noise_v = difference_noise(series(&Detection::v));
  sum.noise_size = difference_noise(series(&Detection::size));
  if (!projection) return sum;

  // The covariance's detection noise: as given, or estimated from the data.
  PlacementNoise noise = projection->noise;
  if (projection->auto_pixel) {
    if (!std::isfinite(sum.noise_u) || !std::isfinite(sum.noise_v))
      throw InputError(name, 0, 0,
                       kTooFewToEstimate + std::string("centre noise (pixel-sigma auto)"));
    noise.pixel = std::max(
        kLeastNoise, std::sqrt(0.5 * (sum.noise_u * sum.noise_u + sum.noise_v * sum.noise_v)));
  }
  if (projection->auto_size) {
    if (!std::isfinite(sum.noise_size))
      throw InputError(name, 0, 0, kTooFewToEstimate + std::string("size noise (size-sigma auto)"));
    noise.size = std::max(kLeastNoise, sum.noise_size);
  }
  sum.noise_used = noise;
  for (const Sighting& s : sightings) {
    // Where the target is, with its covariance: nothing (a gap row, empty
    // pe,pn and R) without a detection, a pose or a place on the ray.
    const std::optional<Detection>& d = s.d;
    std::optional<Fix> fix;
    if (d && s.pose && by_size && d->clipped)
      ++sum.clipped;  // a size cut short would place it too far: not placed
    else if (d && s.pose && by_size)
      fix = place_by_size(projection->camera, *s.pose, *projection->target_size, {d->u, d->v},
                          d->size, noise);
    else if (d && s.pose)
      fix = place_on_plane(projection->camera, *s.pose, projection->plane_height, {d->u, d->v},
                           noise);
    if (d && s.pose) fix ? ++sum.placed : ++sum.not_placed;
    if (fix) sum.ranges.push_back(fix->range);
    const Mat2 R = fix ? fix->R() : Mat2::Zero();
    meas.fixed(s.t, 6);
    meas.fixed(fix ? fix->p.x() : kNaN, 4);
    meas.fixed(fix ? fix->p.y() : kNaN, 4);
    if (by_size) meas.fixed(fix ? fix->p.z() : kNaN, 4);
    meas.exact(fix ? R(0, 0) : kNaN);
    meas.exact(fix ? R(0, 1) : kNaN);
    meas.exact(fix ? R(1, 1) : kNaN);
    meas.end_row();
    if (meas.size() > kChunk) {
      sinks.measurements(meas.str());
      meas.clear();
    }
  }
  if (meas.size()) sinks.measurements(meas.str());
  return sum;
}

std::vector<double> read_frame_times(const std::filesystem::path& path) {
  const std::string name = path.string();
  const std::string text = read_input_text(path);
  CsvReader csv(text, name);
  std::vector<double> times;
  while (csv.next()) {
    // One cell a line: a comma is part of a malformed time, not a column.
    const std::string_view cell = tsp::detail::trim(csv.line_text());
    double t = kNaN;
    if (csv.size() != 1 || parse_number(cell, t) != NumberParse::Ok)
      csv.fail(1, "expected a time in seconds, got '" + std::string(cell) + "'");
    if (!times.empty() && !(t > times.back())) csv.fail(1, "time does not increase");
    times.push_back(t);
  }
  if (times.empty()) throw InputError(name, 0, 0, "no times");
  return times;
}

double difference_noise(const std::vector<double>& x) {
  std::vector<double> d4;
  for (std::size_t k = 0; k + 4 < x.size(); ++k) {
    const double d = x[k] - 4 * x[k + 1] + 6 * x[k + 2] - 4 * x[k + 3] + x[k + 4];
    if (std::isfinite(d)) d4.push_back(std::fabs(d));
  }
  if (d4.size() < 10) return kNaN;
  auto mid = d4.begin() + std::ptrdiff_t(d4.size() / 2);
  std::nth_element(d4.begin(), mid, d4.end());
  return 1.482602218505602 * *mid / std::sqrt(70.0);
}

double decode_fps(const std::filesystem::path& video, std::size_t* frames) {
  cv::VideoCapture cap = open_video(video);
  cv::Mat frame;
  std::size_t n = 0;
  const auto start = std::chrono::steady_clock::now();
  while (cap.read(frame) && !frame.empty())
    ++n;
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (frames) *frames = n;
  return s > 0 ? double(n) / s : 0.0;
}

}  // namespace tsp::vision
