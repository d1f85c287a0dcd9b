#include "vision/render.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.hpp"

namespace tsp::vision {

std::optional<Eigen::Vector2d> render_sphere(const SphereScene& scene,
                                             const Eigen::Vector3d& centre_w, cv::Mat& frame) {
  const CameraModel& cam = scene.camera;
  frame.create(cam.size, CV_8UC3);
  frame.setTo(scene.background);
  const std::optional<Eigen::Vector2d> c = project(cam, scene.pose, centre_w);
  if (!c) return c;

  // The pixels the sphere can touch: a square about its projected centre,
  // its angular radius times the focal length, plus slack for distortion.
  const Eigen::Matrix3d R_c_w = scene.pose.R_w_c().transpose();
  const Eigen::Vector3d p_c = R_c_w * (centre_w - scene.pose.position);
  const double dist = p_c.norm();
  if (dist <= scene.radius) return c;
  const double reach = 1.5 * std::max(cam.K(0, 0), cam.K(1, 1)) * scene.radius /
                           std::sqrt(dist * dist - scene.radius * scene.radius) +
                       3.0;
  const cv::Rect box = cv::Rect(int(std::floor(c->x() - reach)), int(std::floor(c->y() - reach)),
                                int(2 * reach) + 2, int(2 * reach) + 2) &
                       cv::Rect(0, 0, cam.size.width, cam.size.height);
  if (box.area() <= 0) return c;

  const int n = scene.supersample;
  std::vector<cv::Point2d> pixels, rays;
  pixels.reserve(std::size_t(box.area()) * n * n);
  for (int y = box.y; y < box.y + box.height; ++y)
    for (int x = box.x; x < box.x + box.width; ++x)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i)  // sub-pixel centres; pixel (x,y) spans x-0.5..x+0.5
          pixels.emplace_back(x - 0.5 + (i + 0.5) / n, y - 0.5 + (j + 0.5) / n);
  cv::undistortPoints(pixels, rays, cv::Mat(cam.K), cv::Mat(cam.distortion), cv::noArray(),
                      cv::noArray(),
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 30, 1e-12));

  // A ray from the camera centre hits the sphere when its closest approach
  // to the centre is within the radius (and the centre is ahead).
  const double r2 = scene.radius * scene.radius;
  std::size_t k = 0;
  for (int y = box.y; y < box.y + box.height; ++y) {
    cv::Vec3b* row = frame.ptr<cv::Vec3b>(y);
    for (int x = box.x; x < box.x + box.width; ++x) {
      int hits = 0;
      for (int s = 0; s < n * n; ++s, ++k) {
        const Eigen::Vector3d d = Eigen::Vector3d(rays[k].x, rays[k].y, 1.0).normalized();
        const double along = d.dot(p_c);
        if (along > 0 && (p_c - along * d).squaredNorm() <= r2) ++hits;
      }
      if (hits == 0) continue;
      const double a = double(hits) / (n * n);
      for (int ch = 0; ch < 3; ++ch)
        row[x][ch] = cv::saturate_cast<uchar>(a * scene.color[ch] + (1 - a) * scene.background[ch]);
    }
  }
  return c;
}

void draw_detection(cv::Mat& frame, const Detection* d) {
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

namespace {

const char* codec_name(VideoCodec codec) {
  switch (codec) {
    case VideoCodec::ffv1:
      return "FFV1";
    case VideoCodec::mjpg:
      return "MJPG";
    case VideoCodec::mpeg4:
      return "MPEG-4";
  }
  return "?";
}

int fourcc(VideoCodec codec) {
  switch (codec) {
    case VideoCodec::ffv1:
      return cv::VideoWriter::fourcc('F', 'F', 'V', '1');
    case VideoCodec::mjpg:
      return cv::VideoWriter::fourcc('M', 'J', 'P', 'G');
    case VideoCodec::mpeg4:
      // 'mp4v', not FFmpeg's own 'FMP4': the one tag that .avi, .mkv and .mp4
      // all take without FFmpeg falling back (OpenCV 4.6).
      return cv::VideoWriter::fourcc('m', 'p', '4', 'v');
  }
  return 0;
}

}  // namespace

VideoSink::VideoSink(const std::filesystem::path& path, double fps, cv::Size size, VideoCodec codec)
    : path_(path) {
  if (!open(codec, fps, size))
    throw OutputError(path.string() + ": cannot write a video in " + codec_name(codec) +
                      " (FFmpeg)");
}

VideoSink::VideoSink(const std::filesystem::path& path, double fps, cv::Size size, bool lossless)
    : path_(path) {
  if (!(lossless && open(VideoCodec::ffv1, fps, size)) && !open(VideoCodec::mjpg, fps, size))
    throw OutputError(path.string() + ": cannot write a video (FFmpeg)");
}

bool VideoSink::open(VideoCodec codec, double fps, cv::Size size) {
  try {
    writer_.open(path_.string(), cv::CAP_FFMPEG, fourcc(codec), fps, size);
    if (writer_.isOpened() && codec == VideoCodec::mjpg)
      writer_.set(cv::VIDEOWRITER_PROP_QUALITY, 100);
  } catch (const cv::Exception& e) {
    throw OutputError(path_.string() + ": cannot write a video: " + e.err);
  }
  return writer_.isOpened();
}

void VideoSink::write(const cv::Mat& frame) {
  writer_.write(frame);
}

}  // namespace tsp::vision

namespace tsp::vision {

namespace {

// A CSV with a header, read into columns by name ('#' and blank lines skipped).
struct Table {
  std::string name;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<std::size_t> lines;  // file line of each row
  std::size_t column(const std::string& c) const {
    const auto it = std::find(header.begin(), header.end(), c);
    if (it == header.end()) throw InputError(name, 1, 1, "missing column '" + c + "'");
    return std::size_t(it - header.begin());
  }
  // Nothing for an empty cell (a lost row).
  std::optional<double> number(std::size_t row, std::size_t col) const {
    const std::string& cell = col < rows[row].size() ? rows[row][col] : std::string();
    if (cell.empty()) return std::nullopt;
    std::size_t used = 0;
    double x = 0;
    try {
      x = std::stod(cell, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != cell.size() || !std::isfinite(x))
      throw InputError(name, lines[row], 1,
                       "expected a number for " + header[col] + ", got '" + cell + "'");
    return x;
  }
};

Table read_table(const std::filesystem::path& path) {
  Table t{path.string(), {}, {}, {}};
  std::ifstream in(path);
  if (!std::filesystem::is_regular_file(path) || !in)
    throw InputError(t.name, 0, 0, "cannot be read (not a tsp-filter output folder)");
  auto split = [](const std::string& line) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');)
      cells.push_back(c);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    return cells;
  };
  std::size_t n = 0;
  for (std::string line; std::getline(in, line);) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    if (t.header.empty()) {
      t.header = split(line);
    } else {
      t.rows.push_back(split(line));
      t.lines.push_back(n);
    }
  }
  if (t.header.empty()) throw InputError(t.name, 0, 0, "empty (not a tsp-filter output)");
  return t;
}

}  // namespace

FilteredRun read_filtered_run(const std::filesystem::path& dir) {
  FilteredRun run;
  const Table track = read_table(dir / "track.csv");
  const std::size_t t = track.column("t"), pe = track.column("pe"), pn = track.column("pn");
  track.column("status");  // what tells a tsp-filter track from another CSV
  for (std::size_t r = 0; r < track.rows.size(); ++r) {
    const std::optional<double> time = track.number(r, t);
    if (!time) throw InputError(track.name, track.lines[r], 1, "empty t");
    const std::optional<double> e = track.number(r, pe), n = track.number(r, pn);
    if (!run.track.empty() && *time < run.track.back().t)
      throw InputError(track.name, track.lines[r], 1, "time goes back");
    run.track.push_back({*time, e && n ? std::optional(Eigen::Vector2d(*e, *n)) : std::nullopt});
  }
  const Table pred = read_table(dir / "predictions.csv");
  const std::size_t pt = pred.column("t"), ph = pred.column("horizon"), ppe = pred.column("pe"),
                    ppn = pred.column("pn");
  for (std::size_t r = 0; r < pred.rows.size(); ++r) {
    const auto time = pred.number(r, pt), h = pred.number(r, ph), e = pred.number(r, ppe),
               n = pred.number(r, ppn);
    if (!time || !h || !e || !n) continue;  // no estimate to predict from
    if (!run.predictions.empty() && *time < run.predictions.back().t)
      throw InputError(pred.name, pred.lines[r], 1, "time goes back");
    run.predictions.push_back({*time, *h, {*e, *n}});
  }
  return run;
}

void draw_track(cv::Mat& frame, const CameraModel& cam, const CameraPose& pose, double plane_height,
                const FilteredRun& run, double t, double tail) {
  const cv::Scalar yellow(0, 255, 255), magenta(255, 0, 255);
  // 4 fractional bits, as draw_detection; far-off points (nearly on the
  // horizon) would overflow the fixed-point coordinates.
  auto pixel = [&](const Eigen::Vector2d& p) -> std::optional<cv::Point> {
    const auto uv = project(cam, pose, {p.x(), p.y(), plane_height});
    if (!uv || std::abs(uv->x()) > 1e5 || std::abs(uv->y()) > 1e5) return std::nullopt;
    return cv::Point(int(std::lround(uv->x() * 16)), int(std::lround(uv->y() * 16)));
  };
  // The track: a polyline broken where a row is lost or behind the camera.
  std::vector<cv::Point> piece;
  auto flush = [&] {
    if (piece.size() >= 2) cv::polylines(frame, piece, false, yellow, 2, cv::LINE_AA, 4);
    piece.clear();
  };
  const auto first =
      std::lower_bound(run.track.begin(), run.track.end(), t - tail,
                       [](const FilteredRun::TrackPoint& a, double time) { return a.t < time; });
  for (auto it = first; it != run.track.end() && it->t <= t; ++it) {
    const auto px = it->p ? pixel(*it->p) : std::nullopt;
    if (px)
      piece.push_back(*px);
    else
      flush();
  }
  flush();
  // The predicted path made at the last row at or before t (predictions.csv
  // has the track's times; rows without an estimate have none, so a stale
  // path older than the tail is not drawn).
  auto after =
      std::upper_bound(run.predictions.begin(), run.predictions.end(), t,
                       [](double time, const FilteredRun::Prediction& a) { return time < a.t; });
  if (after == run.predictions.begin()) return;
  const double made = std::prev(after)->t;
  if (made < t - tail) return;
  for (auto it = std::prev(after); it->t == made; --it) {
    if (const auto px = pixel(it->p))
      cv::circle(frame, *px, 4 * 16, magenta, cv::FILLED, cv::LINE_AA, 4);
    if (it == run.predictions.begin()) break;
  }
}

}  // namespace tsp::vision
