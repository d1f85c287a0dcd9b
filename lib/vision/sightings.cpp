#include "vision/sightings.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <utility>

#include "core/error.hpp"
#include "io/atomic_output.hpp"
#include "io/csv_reader.hpp"
#include "vision/input_text.hpp"

namespace tsp::vision {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kMaxContainerTime = 1e6;  // s

cv::VideoCapture open_video(const std::filesystem::path& video) {
  const std::string name = video.string();
  complete_interrupted_commits(video);  // a killed tsp-simulate's video, made whole
  if (!std::filesystem::is_regular_file(video)) throw InputError(name, 0, 0, "cannot be read");
  // FFmpeg logs damaged frames to stderr itself ("[mjpeg @ 0x...] overread
  // 8"): quiet it, so that a tool's stderr is its own one line (an
  // OPENCV_FFMPEG_LOGLEVEL set by the user stays).
  ::setenv("OPENCV_FFMPEG_LOGLEVEL", "-8", 0);
  cv::VideoCapture cap;
  try {
    cap.open(name, cv::CAP_FFMPEG);
  } catch (const cv::Exception&) {
  }
  if (!cap.isOpened()) throw InputError(name, 0, 0, "not a video OpenCV (FFmpeg) can read");
  return cap;
}

std::string short_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

std::string size_text(cv::Size s) {
  return std::to_string(s.width) + "x" + std::to_string(s.height);
}

}  // namespace

SightingReader::SightingReader(const std::filesystem::path& video, Detector& detector,
                               const FrameTiming& timing, cv::Size frame_size)
    : SightingReader(video, DetectionSource(), timing, frame_size) {
  detector_ = &detector;
}

SightingReader::SightingReader(const std::filesystem::path& video, DetectionSource source,
                               const FrameTiming& timing, cv::Size frame_size)
    : name_(video.string()),
      capture_(open_video(video)),
      detector_(nullptr),
      source_(std::move(source)),
      timing_(timing),
      frame_size_(frame_size) {
  stats_.container_fps = capture_.get(cv::CAP_PROP_FPS);
  const double stated = capture_.get(cv::CAP_PROP_FRAME_COUNT);
  stats_.container_frames = stated > 0 ? std::size_t(stated) : 0;
  stats_.time_source = !timing.times.empty() ? "timestamps" : timing.fps > 0 ? "fps" : "container";
}

const Sighting* SightingReader::next() {
  if (!primed_) {
    primed_ = true;
    prime_detector();
  }
  bool ok = false;
  try {
    ok = capture_.read(image_);
  } catch (const cv::Exception& e) {
    throw InputError(name_, 0, 0, "frame " + std::to_string(stats_.frames) + ": " + e.err);
  }
  if (!ok || image_.empty()) {
    check_end();
    return nullptr;
  }
  check_size();
  sighting_.frame = stats_.frames;
  sighting_.t = frame_time();
  sighting_.detection = detector_ ? detector_->detect(image_) : source_(stats_.frames, image_);
  sighting_.detection ? ++stats_.detections : ++stats_.gaps;
  ++stats_.frames;
  return &sighting_;
}

// The static clutter learnt before the first detection, from frames
// spread over the video's first ones (every 4th of the first 32, a second
// and a bit at 25 fps): close together, a target that starts slowly would
// stay on the same pixels in most of them and be learnt as clutter. Read
// by a second decoder into one image, each learnt as it comes: holding 32
// frames for the main read cost more (4 ms a frame of fresh memory here)
// than decoding them twice. A damaged video is left to the main read.
void SightingReader::prime_detector() {
  if (!detector_) return;  // detections from elsewhere: nothing to learn
  const DetectorSettings& s = detector_->settings();
  if (s.clutter_every <= 0) return;
  constexpr int kPrimeStep = 4;  // frames between the samples
  try {
    cv::VideoCapture ahead = open_video(name_);
    cv::Mat m;
    cv::Size size;
    int type = -1;
    for (int k = 0, taken = 0; taken < s.clutter_samples && ahead.read(m) && !m.empty(); ++k) {
      if (k == 0) size = m.size(), type = m.type();
      if (m.size() != size || m.type() != type) break;  // refused by check_size in its turn
      if (k % kPrimeStep == 0) detector_->prime(m), ++taken;
    }
  } catch (const cv::Exception&) {
  } catch (const InputError&) {
  }
}

double SightingReader::frame_rate() const {
  return stats_.container_fps > 0 ? stats_.container_fps : timing_.fps > 0 ? timing_.fps : 25.0;
}

void SightingReader::check_size() {
  const std::size_t k = stats_.frames;
  if (k == 0) {
    stats_.width = image_.cols;
    stats_.height = image_.rows;
    if (!frame_size_.empty() && frame_size_ != image_.size())
      throw InputError(name_, 0, 0,
                       "frame size " + size_text(image_.size()) + " is not the calibration's " +
                           size_text(frame_size_));
  } else if (image_.cols != stats_.width || image_.rows != stats_.height) {
    throw InputError(name_, 0, 0, "frame " + std::to_string(k) + " changes size");
  }
}

double SightingReader::frame_time() {
  const std::size_t k = stats_.frames;
  const std::vector<double>& times = timing_.times;
  if (!times.empty() && k >= times.size())
    throw InputError(
        timing_.times_file, 0, 0,
        "has " + std::to_string(times.size()) + " times but the video has more frames");
  double t = !times.empty()    ? times[k]
             : timing_.fps > 0 ? timing_.start + double(k) / timing_.fps
                               : capture_.get(cv::CAP_PROP_POS_MSEC) / 1000.0;
  // A stream without timestamps (raw MJPEG) gives FFmpeg's "no time"
  // (-7.7e12 s) as the frame's time: no video is 11 days long.
  if (times.empty() && timing_.fps <= 0 && !(std::abs(t) <= kMaxContainerTime))
    throw InputError(name_, 0, 0,
                     "frame " + std::to_string(k) + ": the container gives no usable time (" +
                         short_text(t) + " s); give --fps or --timestamps");
  t += timing_.offset;
  if (!(t > last_t_))
    throw InputError(name_, 0, 0,
                     "frame " + std::to_string(k) + ": time " + std::to_string(t) +
                         " s does not increase (container times); give --fps or --timestamps");
  last_t_ = t;
  if (k == 0) stats_.t_first = t;
  stats_.t_last = t;
  return t;
}

void SightingReader::check_end() {
  const std::size_t frames = stats_.frames, stated = stats_.container_frames;
  if (frames == 0) throw InputError(name_, 0, 0, "no frame could be decoded");
  // FFmpeg stops quietly at a cut: a container that states more frames than
  // could be decoded is truncated (1% slack for counts estimated from the
  // duration).
  const std::size_t slack = std::max<std::size_t>(2, stated / 100);
  if (stated > 0 && frames + slack < stated)
    throw InputError(name_, 0, 0,
                     "truncated: " + std::to_string(frames) + " frames decoded of " +
                         std::to_string(stated) + " the container states");
  if (!timing_.times.empty() && timing_.times.size() != frames)
    throw InputError(timing_.times_file, 0, 0,
                     "has " + std::to_string(timing_.times.size()) + " times for " +
                         std::to_string(frames) + " frames");
  stats_.full_searches = detector_ ? detector_->full_searches() : 0;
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

void write_detection_row(CsvWriter& w, const Sighting& s) {
  const std::optional<Detection>& d = s.detection;
  w.integer(std::int64_t(s.frame));
  w.fixed(s.t, 6);
  w.fixed(d ? d->u : kNaN, 3);
  w.fixed(d ? d->v : kNaN, 3);
  w.fixed(d ? d->size : kNaN, 3);
  w.fixed(d ? d->score : kNaN, 2);
  w.fixed(d ? d->confidence : kNaN, 3);
  w.end_row();
}

}  // namespace tsp::vision
