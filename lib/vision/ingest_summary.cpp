#include "vision/ingest_summary.hpp"

#include <algorithm>
#include <nlohmann/json.hpp>

namespace tsp::vision {

namespace {

using nlohmann::json;

std::string absolute_path(const std::filesystem::path& p) {
  return std::filesystem::absolute(p).lexically_normal().string();
}

json placement_json(const IngestSummary& s, const Projection& projection) {
  const PlacementNoise& noise = s.noise_used;
  json j;
  if (projection.by_size())
    j = {{"by", "size"},
         {"target_size", *projection.target_size},
         {"size_sigma", noise.size},
         {"size_sigma_from_data", projection.auto_size},
         {"clipped", s.placement.clipped}};
  else
    j = {
        {"by", "plane"}, {"plane_height", projection.plane_height}, {"height_sigma", noise.height}};
  j["pixel_sigma"] = noise.pixel;
  j["pixel_sigma_from_data"] = projection.auto_pixel;
  j["attitude_sigma_deg"] = noise.attitude_deg;
  j["position_sigma"] = noise.position;
  return j;
}

json camera_json(const Projection& projection) {
  const std::optional<PoseLog>& log = projection.pose_log;
  if (!log) return "fixed";
  const CameraMount& m = projection.mount;
  return {{"pose_log", absolute_path(log->name)},
          {"pose_rows", log->rows.size()},
          {"pose_covers", {log->t_first(), log->t_last()}},
          {"mount_yaw_pitch_roll_deg", {m.yaw_deg, m.pitch_deg, m.roll_deg}},
          {"mount_offset", {m.offset.x(), m.offset.y(), m.offset.z()}}};
}

void add_projection(json& j, const IngestSummary& s, const Projection& projection) {
  const std::vector<double>& ranges = s.placement.ranges;
  j["placed"] = s.placement.placed;
  j["not_placed"] = s.placement.not_placed;
  j["placement"] = placement_json(s, projection);
  if (!ranges.empty())
    j["range"] = {{"min", *std::min_element(ranges.begin(), ranges.end())},
                  {"median", s.placement.median_range()},
                  {"max", *std::max_element(ranges.begin(), ranges.end())}};
  j["camera"] = camera_json(projection);
  j["outputs"].push_back("measurements.csv");
}

}  // namespace

std::string ingest_summary_json(const std::filesystem::path& video, const IngestOptions& options,
                                const IngestSummary& s, const Projection* projection,
                                double decode_fps, const ExternalDetections* external) {
  const VideoStats& v = s.video;
  json j;
  j["tool"] = "tsp-ingest";
  j["input"] = absolute_path(video);
  j["detector"] = external ? "external" : options.detector;
  if (external) {
    json e = {{"file", absolute_path(external->name)},
              {"format", format_name(external->format)},
              {"boxes_read", external->rows},
              {"chosen", external->choice},
              {"frames_with_several", external->frames_with_several},
              {"first_frame", external->first_frame},
              {"sizes", external->has_size},
              {"video", options.detections.file.empty() || video != options.detections.file}};
    if (external->format == ExternalFormat::mot) e["origin"] = external->origin;
    j["external_detections"] = e;
  }
  j["frames"] = v.frames;
  j["detections"] = v.detections;
  j["gaps"] = v.gaps;
  j["full_frame_searches"] = v.full_searches;
  j["frame_size"] = {v.width, v.height};
  j["time"] = {{"source", v.time_source},
               {"start", v.t_first},
               {"end", v.t_last},
               {"covered", v.t_last - v.t_first},
               {"container_fps", v.container_fps}};
  j["outputs"] = {"detections.csv", "summary.json", "config.toml"};
  if (options.overlay) j["outputs"].push_back("overlay.avi");
  if (!options.track.empty()) j["overlay_track"] = absolute_path(options.track);
  if (projection) add_projection(j, s, *projection);
  // NaN (too few consecutive detections) is written as null.
  j["detection_noise"] = {{"u_px", s.noise.u}, {"v_px", s.noise.v}, {"size_px", s.noise.size}};
  j["elapsed_seconds"] = s.seconds;
  j["ingest_fps"] = s.seconds > 0 ? double(v.frames) / s.seconds : 0.0;
  if (decode_fps > 0) {
    j["decode_fps"] = decode_fps;
    j["ingest_over_decode"] = j["ingest_fps"].get<double>() / decode_fps;
  }
  return j.dump(2) + "\n";
}

}  // namespace tsp::vision
