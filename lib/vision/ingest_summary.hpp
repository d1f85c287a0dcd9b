#pragma once
// summary.json of a tsp-ingest run: what was read (frames, times, the
// container's rate), what was found (detections, gaps, the detection noise
// from the data), how the target was placed, and how fast.
//
//   const IngestSummary s = ingest(video, *setup.detector, setup.timing, projection, sinks);
//   out.stage("summary.json", ingest_summary_json(video, options, s, projection, 0.0));
//
// Paths are written absolute, so that the file means the same from any
// folder. A NaN (a noise too few detections to estimate) is written as null.

#include <filesystem>
#include <string>

#include "vision/ingest.hpp"
#include "vision/ingest_options.hpp"

namespace tsp::vision {

/// The JSON text (indented by 2, with a final newline). `decode_fps` > 0
/// (the --benchmark measure) adds it and the ingest/decode ratio. With
/// `external` (--detections) the detector is "external", and
/// "external_detections" says which file, its format and how each frame's
/// box was chosen; `video` is then the detections file when there is no video.
std::string ingest_summary_json(const std::filesystem::path& video, const IngestOptions& options,
                                const IngestSummary& s, const Projection* projection,
                                double decode_fps, const ExternalDetections* external = nullptr);

}  // namespace tsp::vision
