#pragma once
// The overlay video of tsp-ingest, downstream of the filter: every frame
// with its detection marked and, given a tsp-filter run folder on its
// measurements, the filtered track and the predicted path drawn where that
// frame's camera saw them.
//
//   const RunTables run = read_run_tables("out/track");               // lib/run
//   OverlayVideo overlay(out.reserve("overlay.avi"), &projection, &run);
//   sinks.frame = [&](const vision::FrameView& f) { overlay.add(f); };  // ingest's frames
//   ingest(video, detector, timing, &projection, sinks);
//   overlay.close();                                                   // before out.commit()
//
// The track has no height: it is drawn on the plane, or, placed by size, at
// the target's last measured height. The common mistake is a run folder
// from another video: nothing checks that the times match, the track is
// then simply drawn elsewhere or not at all.

#include <filesystem>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>

#include "run/run_folder.hpp"
#include "vision/camera.hpp"
#include "vision/detection.hpp"
#include "vision/ingest.hpp"
#include "vision/placement.hpp"
#include "vision/video_sink.hpp"

namespace tsp::overlay {

/// Marks `detection` on `frame` (a circle of its size and a cross at its
/// centre, with the score), or "no detection" in a gap.
void draw_detection(cv::Mat& frame, const vision::Detection* detection);

/// Draws on `frame` (seen from `pose` through `cam`) the run at time `t` on
/// the plane up = `plane_height`: the filtered track over `tail` seconds up
/// to `t` as a polyline (broken at rows without an estimate), and as dots
/// the predicted path made at the last row at or before `t` that has one
/// (none when that is older than `tail`). Points behind the camera are left
/// out.
void draw_track(cv::Mat& frame, const vision::CameraModel& cam, const vision::CameraPose& pose,
                double plane_height, const RunTables& run, double t, double tail = 3.0);

/// overlay.avi (Motion JPEG at the video's frame rate), written frame by
/// frame; the track is drawn with a projection and a run, else only the
/// detections. Throws OutputError when the video cannot be written.
class OverlayVideo {
 public:
  /// `projection` and `run` (either may be null) must outlive it.
  OverlayVideo(std::filesystem::path path, const vision::Projection* projection,
               const RunTables* run, double tail = 3.0);
  void add(const vision::FrameView& frame);
  /// Finishes the file (nothing when no frame came).
  void close();

 private:
  std::filesystem::path path_;
  const vision::Projection* projection_;
  const RunTables* run_;
  double tail_;
  std::optional<double> target_up_;  ///< [m] the height the track is drawn at
  std::unique_ptr<vision::VideoSink> sink_;
  cv::Mat marked_;
};

}  // namespace tsp::overlay
