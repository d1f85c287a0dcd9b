#include "vision/ingest.hpp"

#include <chrono>
#include <vector>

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

}  // namespace

IngestSummary ingest(const std::filesystem::path& video, Detector& detector,
                     const FrameTiming& timing, const Projection* projection,
                     const IngestSinks& sinks) {
  SightingReader reader(video, detector, timing, projection ? projection->camera.size : cv::Size());
  // Known times are checked against the pose log before any work.
  if (projection && !timing.times.empty())
    check_pose_log_covers(*projection, timing.times.front() + timing.offset,
                          timing.times.back() + timing.offset);
  IngestSummary sum;
  const auto start = std::chrono::steady_clock::now();
  const std::vector<Sighting> sightings = read_sightings(reader, projection, sinks);
  sum.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  sum.video = reader.stats();
  if (sinks.progress) sinks.progress(sum.video.frames, sum.video.frames);
  sum.noise = estimate_detection_noise(sightings);
  if (!projection) return sum;
  sum.noise_used = placement_noise(*projection, sum.noise, video.string());
  sum.placement = place_sightings(*projection, sightings, sum.noise_used, sinks.measurements);
  return sum;
}

}  // namespace tsp::vision
