#pragma once
// tsp-ingest's settings as the tool takes them (flags and config keys of
// the same names, README "tsp-ingest"), checked and turned into what
// ingest() runs: the detector, the frame timing and the projection.
//
//   IngestOptions o;
//   o.calib = "cam.yaml";
//   o.camera_pose = "0,-30,1.5,90,5,0";
//   o.plane_height = 10;
//   IngestSetup run = set_up_ingest(o);       // throws ConfigError naming the option
//   read_camera_files(o, run);                 // calibration, pose log: InputError
//   read_timestamps(o, run);                  // --timestamps
//   ingest("cam.avi", *run.detector, run.timing, run.projection ? &*run.projection : nullptr,
//   sinks);
//
// The files are read apart from the settings' check so that a tool can
// refuse a bad output folder between the two, before the work. The common
// mistake is to give part of a projection (--calib without a camera pose,
// or without a plane height or target size): refused, never guessed.

#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vision/camera.hpp"
#include "vision/contrast_detector.hpp"
#include "vision/detection.hpp"
#include "vision/external_detections.hpp"
#include "vision/placement.hpp"
#include "vision/sightings.hpp"

namespace tsp::vision {

struct IngestOptions {
  // Detector
  std::string detector = "blob";                              ///< blob, contrast, color or motion
  std::string polarity = "bright";                            ///< blob: bright or dark
  BlobSettings blob;                                          ///< polarity from `polarity`
  std::string hsv_min = "0,100,100", hsv_max = "10,255,255";  ///< color: H,S,V
  MotionSettings motion;
  ContrastSettings contrast;            ///< polarity from `polarity`
  ExternalDetectionOptions detections;  ///< a file's detections in place of the detector's
  // Gates, morphology and search
  std::vector<std::string> masks;  ///< "x,y,w,h" each
  DetectorSettings gates;          ///< masks from `masks`
  // Time
  FrameTiming timing;      ///< fps, start, offset; the times from `timestamps`
  std::string timestamps;  ///< a per-frame timestamp file
  // Projection
  std::string calib;                                    ///< OpenCV calibration file
  std::string camera_pose;                              ///< fixed camera: e,n,u,yaw,pitch,roll
  std::string pose;                                     ///< moving camera: the pose log
  std::string mount = "0,0,0", mount_offset = "0,0,0";  ///< with `pose`
  double plane_height = std::nan("");                   ///< [m]; NaN: not on a plane
  double target_size = std::nan("");                    ///< [m]; NaN: not by size
  // Measurement covariance
  std::string pixel_sigma = "0.5", size_sigma = "0.5";  ///< [px] or "auto"
  PlacementNoise noise;  ///< attitude, position, height; pixel and size from the strings
  // Output
  bool overlay = false;
  std::string track;        ///< a tsp-filter run folder drawn on the overlay
  double track_tail = 3.0;  ///< [s]
};

/// What set_up_ingest builds.
struct IngestSetup {
  std::unique_ptr<Detector> detector;
  FrameTiming timing;                         ///< without the times (read_timestamps)
  std::optional<Projection> projection;       ///< without camera and pose log (read_camera_files)
  std::vector<std::filesystem::path> inputs;  ///< the files it will read, besides the video
  std::optional<ExternalSpec> detections;     ///< --detections: the file's, not the detector's
};

/// Checks `o` and builds the detector, the timing and, with all of its
/// options, the projection. Throws ConfigError naming the option.
IngestSetup set_up_ingest(const IngestOptions& o);

/// Reads the projection's calibration and pose log into `setup`. Throws
/// InputError naming the file.
void read_camera_files(const IngestOptions& o, IngestSetup& setup);

/// Reads the timestamp file (when given) into `setup.timing`. Throws
/// InputError naming the file and line.
void read_timestamps(const IngestOptions& o, IngestSetup& setup);

}  // namespace tsp::vision
