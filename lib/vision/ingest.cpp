#include "vision/ingest.hpp"

#include <algorithm>
#include <chrono>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "io/csv_writer.hpp"

namespace tsp::vision {

namespace {

constexpr std::size_t kChunk = 1 << 16;
using Sink = std::function<void(std::string_view)>;

// Text goes out in chunks of about kChunk bytes, the rest at the end.
void send_full(CsvWriter& w, const Sink& sink) {
  if (w.size() <= kChunk) return;
  sink(w.str());
  w.clear();
}
void send_rest(CsvWriter& w, const Sink& sink) {
  if (w.size()) sink(w.str());
}

// The sightings stage: every frame read, its row of detections.csv written,
// shown to the frame sink; the sightings kept for the noise and the placement.
std::vector<Sighting> read_sightings(SightingReader& reader, const Projection* projection,
                                     const IngestSinks& sinks) {
  CsvWriter det(kChunk + 256);
  det.header(kDetectionColumns);
  std::vector<Sighting> sightings;
  while (const Sighting* s = reader.next()) {
    write_detection_row(det, *s);
    if (sinks.frame) {
      const std::optional<CameraPose> pose =
          projection ? camera_at(*projection, s->t) : std::nullopt;
      sinks.frame({reader.image(), s->detection ? &*s->detection : nullptr, reader.frame_rate(),
                   s->t, pose ? &*pose : nullptr});
    }
    sightings.push_back(*s);
    send_full(det, sinks.detections);
    if (sinks.progress && (s->frame % 16 == 0))
      sinks.progress(s->frame, reader.stats().container_frames);
  }
  if (projection) check_pose_log_covers(*projection, reader.stats().t_first, reader.stats().t_last);
  send_rest(det, sinks.detections);
  return sightings;
}

// The placement stage: measurements.csv, a row per sighting.
PlacementStats place_sightings(const Projection& projection, const std::vector<Sighting>& sightings,
                               const PlacementNoise& noise, const Sink& sink) {
  CsvWriter meas(kChunk + 256);
  meas.header(measurement_columns(projection.by_size()));
  PlacementStats stats;
  for (const Sighting& s : sightings) {
    const Placement p = place(projection, s, noise);
    stats.add(p);
    write_measurement_row(meas, s.t, p.fix, projection.by_size());
    send_full(meas, sink);
  }
  send_rest(meas, sink);
  return stats;
}

// The stages after the sightings: the noise and, with a projection, the
// placement. `name` is the input an auto noise without an estimate names.
void finish(IngestSummary& sum, const std::vector<Sighting>& sightings,
            const Projection* projection, const IngestSinks& sinks, const std::string& name) {
  if (sinks.progress) sinks.progress(sum.video.frames, sum.video.frames);
  sum.noise = estimate_detection_noise(sightings);
  if (!projection) return;
  sum.noise_used = placement_noise(*projection, sum.noise, name);
  sum.placement = place_sightings(*projection, sightings, sum.noise_used, sinks.measurements);
}

// A video's frames through `reader` (a detector's or a file's detections).
IngestSummary ingest_video(SightingReader& reader, const std::filesystem::path& video,
                           const FrameTiming& timing, const Projection* projection,
                           const IngestSinks& sinks,
                           const std::function<void(const VideoStats&)>& check_read = {}) {
  // Known times are checked against the pose log before any work.
  if (projection && !timing.times.empty())
    check_pose_log_covers(*projection, timing.times.front() + timing.offset,
                          timing.times.back() + timing.offset);
  IngestSummary sum;
  const auto start = std::chrono::steady_clock::now();
  const std::vector<Sighting> sightings = read_sightings(reader, projection, sinks);
  sum.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  sum.video = reader.stats();
  if (check_read) check_read(sum.video);
  finish(sum, sightings, projection, sinks, video.string());
  return sum;
}

// The frames of a detections file without a video: times from the timing,
// no images.
IngestSummary ingest_frames(const ExternalDetections& detections, const FrameTiming& timing,
                            const Projection* projection, const IngestSinks& sinks,
                            cv::Size frame_size) {
  const std::vector<double>& times = timing.times;
  if (times.empty() && !(timing.fps > 0))
    throw ConfigError("fps: without a video, give --fps (or --timestamps) for the frame times");
  const std::size_t frames = times.empty() ? detections.frame_count() : times.size();
  for (const ExternalBox& b : detections.boxes)
    if (b.frame >= frames)
      throw InputError(detections.files[b.source], b.line, 1,
                       "frame " + std::to_string(b.frame + detections.first_frame) +
                           " is past the last of the " + std::to_string(frames) + " times in " +
                           timing.times_file);
  if (projection && !frame_size.empty() && frame_size != projection->camera.size)
    throw InputError(detections.name, 0, 0,
                     "frame size " + std::to_string(frame_size.width) + "x" +
                         std::to_string(frame_size.height) +
                         " (--frame-size) is not the "
                         "calibration's " +
                         std::to_string(projection->camera.size.width) + "x" +
                         std::to_string(projection->camera.size.height));
  if (frame_size.empty() && projection) frame_size = projection->camera.size;
  if (detections.normalised && frame_size.empty())
    throw ConfigError(
        "frame-size: YOLO's normalised boxes need the frame size; give the video or --frame-size "
        "WxH");
  auto time_of = [&](std::size_t k) {
    return (times.empty() ? timing.start + double(k) / timing.fps : times[k]) + timing.offset;
  };
  IngestSummary sum;
  VideoStats& v = sum.video;
  v.time_source = times.empty() ? "fps" : "timestamps";
  v.width = frame_size.width;
  v.height = frame_size.height;
  v.t_first = time_of(0);
  v.t_last = time_of(frames - 1);
  if (projection) check_pose_log_covers(*projection, v.t_first, v.t_last);
  const auto start = std::chrono::steady_clock::now();
  CsvWriter det(kChunk + 256);
  det.header(kDetectionColumns);
  std::vector<Sighting> sightings(frames);
  for (std::size_t k = 0; k < frames; ++k) {
    Sighting& s = sightings[k];
    s.frame = k;
    s.t = time_of(k);
    s.detection = detections.at(k, frame_size);
    s.detection ? ++v.detections : ++v.gaps;
    write_detection_row(det, s);
    send_full(det, sinks.detections);
    if (sinks.progress && (k % 16 == 0)) sinks.progress(k, frames);
  }
  send_rest(det, sinks.detections);
  v.frames = frames;
  sum.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  finish(sum, sightings, projection, sinks, detections.name);
  return sum;
}

}  // namespace

IngestSummary ingest(const std::filesystem::path& video, Detector& detector,
                     const FrameTiming& timing, const Projection* projection,
                     const IngestSinks& sinks) {
  SightingReader reader(video, detector, timing, projection ? projection->camera.size : cv::Size());
  return ingest_video(reader, video, timing, projection, sinks);
}

IngestSummary ingest(const std::filesystem::path& video, const ExternalDetections& detections,
                     const FrameTiming& timing, const Projection* projection,
                     const IngestSinks& sinks, cv::Size frame_size) {
  if (projection && projection->by_size() && !detections.has_size)
    throw InputError(detections.name, 0, 0,
                     "points without a size (no w,h or size column): placing by --target-size "
                     "needs boxes; place on --plane-height instead");
  if (video.empty()) return ingest_frames(detections, timing, projection, sinks, frame_size);
  SightingReader reader(
      video,
      [&detections](std::size_t k, const cv::Mat& image) { return detections.at(k, image.size()); },
      timing, projection ? projection->camera.size : cv::Size());
  // Every box must fall on a frame of the video.
  auto past_the_end = [&](const VideoStats& v) {
    if (detections.frame_count() <= v.frames) return;
    const auto b = std::find_if(detections.boxes.begin(), detections.boxes.end(),
                                [&](const ExternalBox& x) { return x.frame >= v.frames; });
    throw InputError(detections.files[b->source], b->line, 1,
                     "frame " + std::to_string(b->frame + detections.first_frame) +
                         " is past the video's end (" + std::to_string(v.frames) + " frames in " +
                         video.string() + ")");
  };
  return ingest_video(reader, video, timing, projection, sinks, past_the_end);
}

}  // namespace tsp::vision
