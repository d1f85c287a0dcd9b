#include "overlay/overlay.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace tsp::overlay {

void draw_detection(cv::Mat& frame, const vision::Detection* d) {
  const cv::Scalar green(0, 255, 0), red(0, 0, 255);
  if (!d) {
    cv::putText(frame, "no detection", {8, frame.rows - 10}, cv::FONT_HERSHEY_SIMPLEX, 0.5, red);
    return;
  }
  // Sub-pixel drawing: 4 fractional bits.
  const cv::Point c(int(std::lround(d->u * 16)), int(std::lround(d->v * 16)));
  const int r = int(std::lround((d->size / 2 + 4) * 16));
  cv::circle(frame, c, r, green, 1, cv::LINE_AA, 4);
  cv::line(frame, c - cv::Point(48, 0), c + cv::Point(48, 0), green, 1, cv::LINE_AA, 4);
  cv::line(frame, c - cv::Point(0, 48), c + cv::Point(0, 48), green, 1, cv::LINE_AA, 4);
  char text[64];
  std::snprintf(text, sizeof text, "%.1f", d->score);
  cv::putText(frame, text, {int(d->u) + int(d->size / 2) + 6, int(d->v) - 6},
              cv::FONT_HERSHEY_SIMPLEX, 0.4, green);
}

void draw_track(cv::Mat& frame, const vision::CameraModel& cam, const vision::CameraPose& pose,
                double plane_height, const RunTables& run, double t, double tail) {
  const cv::Scalar yellow(0, 255, 255), magenta(255, 0, 255);
  // 4 fractional bits, as draw_detection; far-off points (nearly on the
  // horizon) would overflow the fixed-point coordinates.
  auto pixel = [&](const Vec2& p) -> std::optional<cv::Point> {
    const auto uv = vision::project(cam, pose, {p.x(), p.y(), plane_height});
    if (!uv || std::abs(uv->x()) > 1e5 || std::abs(uv->y()) > 1e5) return std::nullopt;
    return cv::Point(int(std::lround(uv->x() * 16)), int(std::lround(uv->y() * 16)));
  };
  // The track: a polyline broken where a row has no estimate or is behind the camera.
  std::vector<cv::Point> piece;
  auto flush = [&] {
    if (piece.size() >= 2) cv::polylines(frame, piece, false, yellow, 2, cv::LINE_AA, 4);
    piece.clear();
  };
  const auto first = std::lower_bound(run.track.begin(), run.track.end(), t - tail,
                                      [](const TrackRow& a, double time) { return a.t < time; });
  for (auto it = first; it != run.track.end() && it->t <= t; ++it) {
    const auto px = it->has_estimate() ? pixel(it->x) : std::nullopt;
    if (px)
      piece.push_back(*px);
    else
      flush();
  }
  flush();
  // The predicted path made at the last row at or before t (predictions.csv
  // has the track's times; rows without an estimate have none, so a stale
  // path older than the tail is not drawn).
  auto after = std::upper_bound(run.predictions.begin(), run.predictions.end(), t,
                                [](double time, const PredictionRow& a) { return time < a.t; });
  if (after == run.predictions.begin()) return;
  const double made = std::prev(after)->t;
  if (made < t - tail) return;
  for (auto it = std::prev(after); it->t == made; --it) {
    if (const auto px = pixel(it->x))
      cv::circle(frame, *px, 4 * 16, magenta, cv::FILLED, cv::LINE_AA, 4);
    if (it == run.predictions.begin()) break;
  }
}

OverlayVideo::OverlayVideo(std::filesystem::path path, const vision::Projection* projection,
                           const RunTables* run, double tail)
    : path_(std::move(path)), projection_(projection), run_(run), tail_(tail) {
  if (projection_ && !projection_->by_size()) target_up_ = projection_->plane_height;
}

void OverlayVideo::add(const vision::FrameView& f) {
  if (!sink_)
    sink_ = std::make_unique<vision::VideoSink>(path_, f.fps, f.image.size(), /*lossless=*/false);
  // By size, the height of the target's last placement: its place alone,
  // without a covariance (no sigma, no Jacobian).
  const vision::Detection* d = f.detection;
  if (run_ && projection_ && projection_->by_size() && d && f.pose && !d->clipped)
    if (const auto fix =
            vision::place_by_size(projection_->camera, *f.pose, *projection_->target_size,
                                  {d->u, d->v}, d->size, {.pixel = 0, .size = 0}))
      target_up_ = fix->p.z();
  f.image.copyTo(marked_);
  if (run_ && projection_ && f.pose && target_up_)
    draw_track(marked_, projection_->camera, *f.pose, *target_up_, *run_, f.t, tail_);
  draw_detection(marked_, f.detection);
  sink_->write(marked_);
}

void OverlayVideo::close() {
  if (sink_) sink_->close();
}

}  // namespace tsp::overlay
