#pragma once
// The first stage of tsp-ingest: a video read frame by frame into
// sightings, each frame's time and what the detector found in it (or a
// gap). Streamed: one frame in memory at a time, however long the video.
//
//   SightingReader video("clip.avi", detector, timing);   // opens it; throws InputError
//   CsvWriter csv;
//   csv.header(kDetectionColumns);
//   while (const Sighting* s = video.next())              // the checks of the end included
//     write_detection_row(csv, *s);                        // detections.csv
//
// Frame times come from a timestamp file, from start + k / fps, or from the
// container, in that order of precedence (FrameTiming). The common mistake
// is to trust a container whose times do not increase: such a video is
// refused with a pointer to --fps or --timestamps, never reordered.

#include <cstddef>
#include <filesystem>
#include <functional>
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>
#include <optional>
#include <string>
#include <vector>

#include "io/csv_writer.hpp"
#include "vision/detection.hpp"

namespace tsp::vision {

/// Where frame times come from: a per-frame timestamp file, frame k at
/// start + k / fps, or the container's timestamps (in that order of
/// precedence); any of them plus `offset` (video clock to log clock).
struct FrameTiming {
  std::vector<double> times;  ///< non-empty: time of frame k is times[k] (read_frame_times)
  std::string times_file;     ///< where `times` came from (for messages)
  double fps = 0.0;           ///< > 0: times from the frame index; 0: from the container
  double start = 0.0;         ///< [s] time of frame 0 with fps
  double offset = 0.0;        ///< [s] added to every frame time
};

/// A timestamp file: one time in seconds per line, frame 0 first; blank
/// lines and lines starting with '#' skipped; numbers in the grammar of
/// tsp::parse_number. Throws InputError with the line for a malformed,
/// non-finite or non-increasing time.
std::vector<double> read_frame_times(const std::filesystem::path& path);

/// One frame as the detector saw it.
struct Sighting {
  std::size_t frame = 0;               ///< index in the video, from 0
  double t = 0.0;                      ///< the frame's time, with the offset [s]
  std::optional<Detection> detection;  ///< nothing: a gap
};

/// What reading the video found out; complete once next() returned nothing.
struct VideoStats {
  std::size_t frames = 0, detections = 0, gaps = 0;
  std::size_t full_searches = 0;     ///< frames the detector searched whole
  std::size_t container_frames = 0;  ///< the count the container states (0: unknown)
  double container_fps = 0.0;
  double t_first = 0.0, t_last = 0.0;  ///< [s]
  int width = 0, height = 0;
  std::string time_source;  ///< "timestamps", "fps" or "container"
};

/// What finds the target in a frame other than a Detector (detections read
/// from a file): the frame's index and image in, the detection or a gap out.
using DetectionSource = std::function<std::optional<Detection>(std::size_t, const cv::Mat&)>;

/// Reads `video` frame by frame and runs `detector` on each. Throws
/// InputError for a video that cannot be opened, has no frames, stops short
/// of the frame count its container states, changes size, is not
/// `frame_size` (when given: the calibration's), or whose times do not
/// increase; and for a timestamp file with another count of times.
class SightingReader {
 public:
  SightingReader(const std::filesystem::path& video, Detector& detector, const FrameTiming& timing,
                 cv::Size frame_size = {});
  /// The same with the detections from `source` (no full searches).
  SightingReader(const std::filesystem::path& video, DetectionSource source,
                 const FrameTiming& timing, cv::Size frame_size = {});

  /// The next frame's sighting; nullptr after the last (once the video is
  /// checked whole). Valid until the next call.
  const Sighting* next();
  /// The image of the last sighting.
  const cv::Mat& image() const { return image_; }
  const VideoStats& stats() const { return stats_; }
  /// Frames per second for a video written from these frames: the
  /// container's, else --fps, else 25.
  double frame_rate() const;

 private:
  void prime_detector();
  void check_size();
  double frame_time();
  void check_end();

  std::string name_;
  cv::VideoCapture capture_;
  Detector* detector_;  ///< nullptr: source_
  DetectionSource source_;
  const FrameTiming& timing_;
  cv::Size frame_size_;
  cv::Mat image_;
  Sighting sighting_;
  VideoStats stats_;
  double last_t_ = -1e300;
  bool primed_ = false;  ///< the detector has learnt the clutter of the first frames
};

/// Frames per second of decoding alone (the reference for ingest speed).
double decode_fps(const std::filesystem::path& video, std::size_t* frames = nullptr);

/// The header of detections.csv, comma separated. `confidence` (0..1) came
/// last, after the first form (frame,t,u,v,size,score): readers take the
/// columns by name or by position from the left, so both forms read.
inline constexpr const char* kDetectionColumns = "frame,t,u,v,size,score,confidence";

/// Appends the row of `s` to `w`: frame, t with 6 decimals, u, v and size
/// with 3, score with 2, confidence with 3; a gap has empty
/// u,v,size,score,confidence.
void write_detection_row(CsvWriter& w, const Sighting& s);

}  // namespace tsp::vision
