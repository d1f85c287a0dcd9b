// The stages of tsp-ingest one by one: sightings from a video rendered here
// (every frame, its time, the detection or a gap), the detection noise of
// their series, placement of each into a measurement-log row, and the
// options checked into a run. The tool end to end is tests/apps.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "../support/tool_runner.hpp"
#include "core/error.hpp"
#include "io/csv_writer.hpp"
#include "vision/detection_noise.hpp"
#include "vision/ingest_options.hpp"
#include "vision/placement.hpp"
#include "vision/render.hpp"
#include "vision/sightings.hpp"

namespace fs = std::filesystem;
using namespace tsp::vision;

namespace {

CameraModel camera() {
  CameraModel cam;
  cam.K = cv::Matx33d(400, 0, 159.5, 0, 400, 119.5, 0, 0, 1);
  cam.distortion = {0, 0, 0, 0, 0};
  cam.size = {320, 240};
  return cam;
}

const CameraPose kPose{{0, -60, 0}, 90, 0, 0};  // at (0,-60,0) looking north

// A detection at (u, v), `size` across.
Detection seen_at(double u, double v, double size) {
  Detection d;
  d.u = u;
  d.v = v;
  d.size = size;
  d.score = 20.0;
  return d;
}

template <typename F>
std::string error_of(F f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST(FrameTimes, OneTimeALineCommentsAndBlanksSkipped) {
  tsp::testing::Scratch dir("frame-times");
  const fs::path p = dir.work() / "times.txt";
  tsp::testing::spit(p, "# frame times\n\n  10.5\n+11\r\n1.15e1 \n");
  EXPECT_EQ(read_frame_times(p), (std::vector<double>{10.5, 11.0, 11.5}));
  const auto error = [&](const std::string& text) {
    tsp::testing::spit(p, text);
    return error_of([&] { read_frame_times(p); });
  };
  const std::string name = p.string();
  EXPECT_EQ(error("1\n2\n1.5\n"), name + ":3:1: time does not increase");
  EXPECT_EQ(error("1\n 1,5\n"), name + ":2:1: expected a time in seconds, got '1,5'");
  EXPECT_EQ(error("1\nnan\n"), name + ":2:1: expected a time in seconds, got 'nan'");
  EXPECT_EQ(error("# none\n"), name + ": no times");
  EXPECT_EQ(error_of([&] { read_frame_times(dir.work() / "absent.txt"); }),
            (dir.work() / "absent.txt").string() + ": cannot be read");
}

TEST(Sightings, EveryFrameWithItsTimeAndTheDetectionOrAGap) {
  // A sphere crossing the view from left to right; it is outside at first.
  tsp::testing::Scratch dir("sightings");
  const fs::path video = dir.work() / "cross.avi";
  SphereScene scene{camera(), kPose};
  const int frames = 30;
  std::vector<std::optional<Eigen::Vector2d>> truth;
  {
    VideoSink sink(video, 10.0, scene.camera.size, VideoCodec::ffv1);
    cv::Mat image;
    for (int k = 0; k < frames; ++k) {
      const Eigen::Vector3d p(-30.0 + k * 2.0, 0, 0);  // 2 m, 13 px a frame
      render_sphere(scene, p, image);
      truth.push_back(project(scene.camera, scene.pose, p));
      sink.write(image);
    }
  }
  BlobDetector detector({}, {});
  FrameTiming timing;
  timing.fps = 10;
  timing.start = 100;
  timing.offset = 0.5;
  SightingReader reader(video, detector, timing, scene.camera.size);
  std::size_t k = 0, detected = 0;
  tsp::CsvWriter csv;
  while (const Sighting* s = reader.next()) {
    EXPECT_EQ(s->frame, k);
    EXPECT_NEAR(s->t, 100.5 + 0.1 * double(k), 1e-12);
    const bool inside = truth[k]->x() > 15 && truth[k]->x() < 305;
    if (inside) {
      ASSERT_TRUE(s->detection) << "frame " << k;
      EXPECT_NEAR(s->detection->u, truth[k]->x(), 0.2) << "frame " << k;
      EXPECT_NEAR(s->detection->v, truth[k]->y(), 0.2) << "frame " << k;
    }
    if (truth[k]->x() < -15) {
      EXPECT_FALSE(s->detection) << "frame " << k;
    }
    detected += s->detection.has_value();
    if (k == 0) write_detection_row(csv, *s);
    ++k;
  }
  EXPECT_EQ(k, std::size_t(frames));
  const VideoStats& st = reader.stats();
  EXPECT_EQ(st.frames, std::size_t(frames));
  EXPECT_EQ(st.detections, detected);
  EXPECT_EQ(st.gaps, frames - detected);
  EXPECT_EQ(st.time_source, "fps");
  EXPECT_NEAR(st.t_last - st.t_first, 2.9, 1e-12);
  EXPECT_EQ(csv.str(), "0,100.500000,,,,,\n");  // frame 0 is a gap: empty cells, never zeros

  // The calibration's size is checked at the first frame.
  BlobDetector again({}, {});
  SightingReader wrong(video, again, timing, {640, 480});
  EXPECT_EQ(error_of([&] { wrong.next(); }),
            video.string() + ": frame size 320x240 is not the calibration's 640x480");
}

TEST(DetectionNoise, TheSeriesKeepTheirGaps) {
  // u noisy, v smooth, size constant; every sixth frame a gap.
  std::vector<Sighting> seen;
  std::vector<double> u;
  for (int k = 0; k < 120; ++k) {
    Sighting s{std::size_t(k), 0.04 * k, std::nullopt};
    const double x = 100 + 2.0 * k + ((k * 7919) % 13 - 6) * 0.1;
    if (k % 6 != 5) s.detection = seen_at(x, 50 + 0.5 * k, 8.0);
    u.push_back(s.detection ? x : std::nan(""));
    seen.push_back(s);
  }
  const DetectionNoise n = estimate_detection_noise(seen);
  EXPECT_EQ(n.u, difference_noise(u));
  EXPECT_GT(n.u, 0.05);
  EXPECT_LT(n.v, 1e-9);
  EXPECT_LT(n.size, 1e-9);
  EXPECT_TRUE(std::isnan(estimate_detection_noise({seen.begin(), seen.begin() + 8}).u));
}

TEST(Placement, EachSightingARowPlacedOrAGap) {
  Projection plane;
  plane.camera = camera();
  plane.pose = kPose;
  Projection size = plane;
  size.target_size = 1.0;
  const Detection centre = seen_at(159.5, 119.5, 400.0 / 60);  // 1 m at 60 m, on the axis
  Detection clipped = centre;
  clipped.clipped = true;

  // 40 px below the centre the ray falls 1 in 10: it meets up = -6 60 m ahead.
  plane.plane_height = -6;
  const Placement on_plane = place(plane, {0, 1.0, seen_at(159.5, 159.5, 6.0)}, plane.noise);
  ASSERT_TRUE(on_plane.fix);
  EXPECT_NEAR(on_plane.fix->p.x(), 0.0, 1e-9);
  EXPECT_NEAR(on_plane.fix->p.y(), 0.0, 1e-9);
  const Placement by_size = place(size, {0, 1.0, centre}, size.noise);
  ASSERT_TRUE(by_size.fix);
  EXPECT_NEAR(by_size.fix->range, 60.0, 0.01);
  const Placement cut = place(size, {1, 1.1, clipped}, size.noise);
  EXPECT_TRUE(cut.seen && cut.clipped && !cut.fix);
  const Placement gap = place(size, {2, 1.2, std::nullopt}, size.noise);
  EXPECT_FALSE(gap.seen || gap.fix);

  PlacementStats stats;
  for (const Placement& p : {by_size, cut, gap})
    stats.add(p);
  EXPECT_EQ(stats.placed, 1u);
  EXPECT_EQ(stats.not_placed, 1u);  // the clipped one counts as seen, not placed
  EXPECT_EQ(stats.clipped, 1u);
  EXPECT_NEAR(stats.median_range(), 60.0, 0.01);

  tsp::CsvWriter csv;
  csv.header(measurement_columns(true));
  write_measurement_row(csv, 1.1, cut.fix, true);
  EXPECT_EQ(csv.str(), "t,pe,pn,pu,r_ee,r_en,r_nn\n1.100000,,,,,,\n");
}

TEST(Placement, ThePoseLogMustCoverTheVideo) {
  Projection moving;
  moving.pose_log =
      parse_pose_log("t,pe,pn,pu,roll,pitch,yaw\n1,0,0,0,0,0,0\n5,0,0,0,0,0,0\n", "own.csv");
  EXPECT_TRUE(camera_at(moving, 3.0));
  EXPECT_FALSE(camera_at(moving, 5.5));
  EXPECT_NO_THROW(check_pose_log_covers(moving, 1.0, 5.0));
  EXPECT_EQ(error_of([&] { check_pose_log_covers(moving, 0.0, 7.96); }),
            "own.csv: pose log covers 1.0..5.0 s but the video runs 0.0..7.96 s");
  moving.auto_pixel = true;
  EXPECT_EQ(error_of([&] {
              placement_noise(moving, {std::nan(""), 0.1, 0.1}, "v.avi");
            }),
            "v.avi: too few runs of 5 consecutive detections (10 needed) to estimate the centre "
            "noise (pixel-sigma auto)");
  EXPECT_EQ(placement_noise(moving, {0.001, 0.001, 0.2}, "v.avi").pixel, 0.01);  // kept above
}

TEST(IngestOptions, CheckedIntoADetectorATimingAndAProjection) {
  IngestOptions o;
  o.calib = "cam.yaml";
  o.camera_pose = "0,-60,0,90,9.5,0";
  o.plane_height = 10;
  o.timestamps = "times.txt";
  o.pixel_sigma = "auto";
  const IngestSetup run = set_up_ingest(o);
  ASSERT_TRUE(run.detector);
  ASSERT_TRUE(run.projection);
  EXPECT_FALSE(run.projection->by_size());
  EXPECT_EQ(run.projection->plane_height, 10.0);
  EXPECT_EQ(run.projection->pose.pitch_deg, 9.5);
  EXPECT_TRUE(run.projection->auto_pixel);
  EXPECT_FALSE(run.projection->auto_size);  // size noise only places by size
  EXPECT_EQ(run.inputs, (std::vector<fs::path>{"times.txt", "cam.yaml"}));

  const auto error = [](IngestOptions bad) { return error_of([&] { set_up_ingest(bad); }); };
  IngestOptions part = o;
  part.camera_pose.clear();
  EXPECT_EQ(error(part),
            "projection needs all of --calib, --camera-pose (or --pose) and --plane-height (or "
            "--target-size)");
  IngestOptions track = o;
  track.track = "run";
  EXPECT_EQ(error(track), "track: draws on the overlay; give --overlay");
  IngestOptions mount = o;
  mount.mount = "0,0,5";
  EXPECT_NE(error(mount).find("mount, mount-offset: place the camera on the body"),
            std::string::npos);
  IngestOptions mask = o;
  mask.masks = {"1,2,3"};
  EXPECT_EQ(error(mask), "mask: expected 4 comma-separated numbers, got '1,2,3'");
  EXPECT_THROW(set_up_ingest(mask), tsp::ConfigError);
}
