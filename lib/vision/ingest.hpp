#pragma once
// One tsp-ingest run, the three stages composed: sightings from the frames
// (sightings.hpp), the detection noise from them (detection_noise.hpp), and
// with a projection each sighting placed into the measurement log
// (placement.hpp). Text goes to sinks in chunks, as it is made.
//
//   IngestSinks sinks;
//   sinks.detections = [&](std::string_view text) { out.append("detections.csv", text); };
//   sinks.measurements = [&](std::string_view text) { out.append("measurements.csv", text); };
//   const IngestSummary s = ingest("clip.avi", detector, timing, &projection, sinks);
//
// With detections from another detector (a file, external_detections.hpp)
// the second entry point takes them in place of a detector; the rest is the
// same, and without a video the frames are the file's.
//
// The target is placed once every frame has been read: the detection noise
// in the covariance may be estimated from the whole video (auto). The
// common mistake is to expect measurements.csv before the end of the video.

#include <cstddef>
#include <filesystem>
#include <functional>
#include <string_view>

#include "vision/camera.hpp"
#include "vision/detection.hpp"
#include "vision/detection_noise.hpp"
#include "vision/external_detections.hpp"
#include "vision/placement.hpp"
#include "vision/sightings.hpp"

namespace tsp::vision {

/// One frame and what ingest made of it, for an overlay video.
struct FrameView {
  const cv::Mat& image;
  const Detection* detection;  ///< nullptr in a gap
  double fps;                  ///< the container's frame rate, else --fps, else 25
  double t;                    ///< the frame's time [s]
  const CameraPose* pose;  ///< with a projection, the camera then (nullptr outside the pose log)
};

struct IngestSinks {
  std::function<void(std::string_view)> detections;    ///< detections.csv, in chunks
  std::function<void(std::string_view)> measurements;  ///< measurements.csv (with a projection)
  std::function<void(std::size_t done, std::size_t total)> progress;  ///< total 0 when unknown
  /// Each frame as it was read, for an overlay video.
  std::function<void(const FrameView& view)> frame;
};

struct IngestSummary {
  VideoStats video;
  /// The detections' own noise, estimated from the data; NaN with too few
  /// consecutive detections.
  DetectionNoise noise;
  PlacementStats placement;   ///< with a projection
  PlacementNoise noise_used;  ///< with a projection: what the covariance used
  double seconds = 0.0;       ///< wall time of the read and detect loop
};

/// Runs `detector` over every frame of `video` and writes detections.csv
/// and, with a projection, measurements.csv. Throws InputError as
/// SightingReader does, when the projection's calibration size is not the
/// frame size, when its pose log does not cover every frame's time, and
/// when an auto detection noise cannot be estimated.
IngestSummary ingest(const std::filesystem::path& video, Detector& detector,
                     const FrameTiming& timing, const Projection* projection,
                     const IngestSinks& sinks);

/// The same with the boxes of `detections` in place of a detector. With a
/// `video` (non-empty) its frames give the times, the frame size and the
/// overlay, and a box on a frame past its end is an InputError at the box's
/// line. Without one there are no images (no frame sink): frame k is at
/// timing.times[k] (their count the frames') or start + k / fps (frames up
/// to the last with a box), in a frame of `frame_size`, else the
/// calibration's, else unknown. Throws InputError naming the file when
/// placing by size with points (no box sizes).
IngestSummary ingest(const std::filesystem::path& video, const ExternalDetections& detections,
                     const FrameTiming& timing, const Projection* projection,
                     const IngestSinks& sinks, cv::Size frame_size = {});

}  // namespace tsp::vision
