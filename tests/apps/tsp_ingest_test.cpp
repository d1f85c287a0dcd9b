// tsp-ingest end to end: a video rendered by tsp-simulate (a sphere on a
// known path, a known camera) goes through the tool and comes back as pixel
// centres and positions; bad inputs fail with one line and write nothing.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/videoio.hpp>

#include "../support/test_paths.hpp"
#include "../support/tool_runner.hpp"
#include "vision/camera.hpp"
#include "vision/pose_log.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const std::string kIngest = std::string(TSP_BINARY_DIR) + "/apps/tsp-ingest/tsp-ingest";
const std::string kSimulate = std::string(TSP_BINARY_DIR) + "/apps/tsp-simulate/tsp-simulate";
const std::string kFilter = std::string(TSP_BINARY_DIR) + "/apps/tsp-filter/tsp-filter";
const std::string kReport = std::string(TSP_BINARY_DIR) + "/apps/tsp-report/tsp-report";
const fs::path kClip = fs::path(TSP_REAL_DATA_DIR) / "antiuav-ir" / "clip4.avi";
const std::string kPose = "0,-60,0,90,9.5,0";  // tsp-simulate's default camera

using tsp::testing::slurp;
using Result = tsp::testing::ToolResult;

// Rows of a CSV (header and '#' lines skipped), cells split on ','.
std::vector<std::vector<std::string>> rows(const fs::path& p) {
  std::vector<std::vector<std::string>> out;
  std::istringstream in(slurp(p));
  bool header = true;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    if (header) {
      header = false;
      continue;
    }
    std::vector<std::string> cells;
    std::size_t start = 0;
    while (true) {
      const std::size_t end = line.find(',', start);
      cells.push_back(line.substr(start, end - start));
      if (end == std::string::npos) break;
      start = end + 1;
    }
    out.push_back(cells);
  }
  return out;
}

class Ingest : public ::testing::Test {
 protected:
  // A shell command line, run in the test's own folder.
  Result run(const std::string& command) const { return scratch_.shell(command); }
  // A rendered flight: sim.csv (truth), sim.avi, sim.yaml.
  void simulate(const std::string& extra = "") {
    const Result r = run(kSimulate +
                         " --shape gerono --rate 25 --duration 8 --sigma 0 -o sim.csv "
                         "--video sim.avi -q " +
                         extra);
    ASSERT_EQ(r.code, 0) << r.err;
  }
  // Bad usage or input: `tsp-ingest ARGS` exits with `code`, one line that
  // starts "tsp-ingest: error: " and contains `message`, and no out/.
  struct Refused {
    std::string args, message;
    int code;
  };
  void expect_refused(const std::vector<Refused>& cases) const {
    for (const Refused& c : cases) {
      const Result r = run(kIngest + " " + c.args);
      EXPECT_EQ(r.code, c.code) << c.args << ": " << r.err;
      EXPECT_EQ(r.err.rfind("tsp-ingest: error: ", 0), 0u) << r.err;
      EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
      EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << ": " << r.err;
      EXPECT_FALSE(fs::exists(dir_ / "out")) << c.args;
    }
  }
  tsp::testing::Scratch scratch_{"tsp-ingest-test"};
  const fs::path& dir_ = scratch_.work();
};

// A measurements.csv row's position error against (pe, pn), in units of
// what half a pixel allows there: R is sigma^2 J J^T with sigma 0.5 px, so
// sqrt(largest eigenvalue of R) is how far half a pixel moves the point.
double half_pixels_off(const std::vector<std::string>& meas, double pe, double pn) {
  Eigen::Matrix2d R;
  R << std::stod(meas[3]), std::stod(meas[4]), std::stod(meas[4]), std::stod(meas[5]);
  const double half_px_m =
      std::sqrt(Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(R).eigenvalues().maxCoeff());
  return std::hypot(std::stod(meas[1]) - pe, std::stod(meas[2]) - pn) / half_px_m;
}

}  // namespace

TEST_F(Ingest, RoundTripRecoversPixelCentresAndPositions) {
  simulate();
  const Result r = run(kIngest + " sim.avi -o out -q --calib sim.yaml --camera-pose " + kPose +
                       " --plane-height 10 --pixel-sigma 0.5");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto truth = rows(dir_ / "sim.csv");  // t,pe,pn,truth_pe,truth_pn
  const auto det = rows(dir_ / "out" / "detections.csv");
  const auto meas = rows(dir_ / "out" / "measurements.csv");
  ASSERT_EQ(truth.size(), 200u);
  ASSERT_EQ(det.size(), truth.size());
  ASSERT_EQ(meas.size(), truth.size());

  const tsp::vision::CameraModel cam = tsp::vision::read_calibration(dir_ / "sim.yaml");
  tsp::vision::CameraPose pose{{0, -60, 0}, 90, 9.5, 0};
  double worst_px = 0, worst_ratio = 0;
  for (std::size_t k = 0; k < truth.size(); ++k) {
    const Eigen::Vector3d p(std::stod(truth[k][3]), std::stod(truth[k][4]), 10.0);
    const Eigen::Vector2d uv = *tsp::vision::project(cam, pose, p);
    ASSERT_FALSE(det[k][2].empty()) << "frame " << k << " not detected";
    const double px = std::hypot(std::stod(det[k][2]) - uv.x(), std::stod(det[k][3]) - uv.y());
    worst_px = std::max(worst_px, px);
    EXPECT_LT(px, 0.5) << "frame " << k;
    EXPECT_NEAR(std::stod(meas[k][0]), std::stod(truth[k][0]), 1e-6);
    const double off = half_pixels_off(meas[k], p.x(), p.y());
    worst_ratio = std::max(worst_ratio, off);
    EXPECT_LT(off, 1.0) << "frame " << k;
  }
  std::printf(
      "round trip: worst pixel error %.3f px; worst position error %.2f of what half a "
      "pixel allows\n",
      worst_px, worst_ratio);

  const json s = json::parse(slurp(dir_ / "out" / "summary.json"));
  EXPECT_EQ(s["frames"], 200);
  EXPECT_EQ(s["detections"], 200);
  EXPECT_EQ(s["gaps"], 0);
  EXPECT_EQ(s["placed"], 200);
  EXPECT_NEAR(s["time"]["covered"].get<double>(), 7.96, 1e-9);

  // The measurement log is one tsp-filter reads, with its own covariance.
  const Result f = run(kFilter + " out/measurements.csv -o filtered -q");
  EXPECT_EQ(f.code, 0) << f.err;
}

TEST_F(Ingest, PoseLogOfAStillCameraGivesTheFixedCamerasPositions) {
  // The fixed camera as a pose log: a body at its place with its angles and
  // the camera on the default mount, the rows off the frame times.
  simulate();
  {
    std::ofstream(dir_ / "euler.csv") << "t,x,y,z,roll,pitch,yaw\n"
                                         "-1,0,-60,0,0,9.5,90\n3.3,0,-60,0,0,9.5,90\n"
                                         "9,0,-60,0,0,9.5,90\n";
    // Or a body facing east 1 m south of it, the camera 1 m to its left
    // (north) and turned left by 90 with the pitch: the same camera again,
    // through the mount and its offset.
    std::ofstream(dir_ / "turned.csv") << "t,pe,pn,pu,roll,pitch,yaw\n"
                                          "0,0,-61,0,0,0,0\n8,0,-61,0,0,0,0\n";
  }
  const std::string common = " --calib sim.yaml --plane-height 10 -q";
  ASSERT_EQ(run(kIngest + " sim.avi -o fixed --camera-pose " + kPose + common).code, 0);
  const Result a = run(kIngest + " sim.avi -o euler --pose euler.csv" + common);
  ASSERT_EQ(a.code, 0) << a.err;
  const Result b = run(kIngest +
                       " sim.avi -o turned --pose turned.csv --mount 90,9.5,0 "
                       "--mount-offset 0,1,0" +
                       common);
  ASSERT_EQ(b.code, 0) << b.err;
  const auto fixed = rows(dir_ / "fixed" / "measurements.csv");
  ASSERT_EQ(fixed.size(), 200u);
  for (const char* run_dir : {"euler", "turned"}) {
    const auto moving = rows(dir_ / run_dir / "measurements.csv");
    ASSERT_EQ(moving.size(), fixed.size());
    for (std::size_t k = 0; k < fixed.size(); ++k)
      for (std::size_t c = 0; c < 6; ++c) {
        const double x = std::stod(fixed[k][c]), y = std::stod(moving[k][c]);
        EXPECT_NEAR(x, y, 1e-4 + 1e-6 * std::fabs(x)) << run_dir << " row " << k << " col " << c;
      }
  }
}

TEST_F(Ingest, FramesWithoutTheTargetAreGapRowsInBothFiles) {
  // A long lens: the eight is wider than the view, the sphere leaves it.
  simulate("--focal 1500");
  const Result r = run(kIngest + " sim.avi -o out -q --calib sim.yaml --camera-pose " + kPose +
                       " --plane-height 10 --fps 10 --start 100 --time-offset 0.5");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto det = rows(dir_ / "out" / "detections.csv");
  const auto meas = rows(dir_ / "out" / "measurements.csv");
  ASSERT_EQ(det.size(), 200u);
  std::size_t gaps = 0;
  for (std::size_t k = 0; k < det.size(); ++k) {
    EXPECT_EQ(det[k][0], std::to_string(k));
    EXPECT_NEAR(std::stod(det[k][1]), 100.5 + k / 10.0, 1e-6);  // --fps, --start, --time-offset
    const bool gap = det[k][2].empty();
    gaps += gap;
    EXPECT_EQ(det[k][3].empty(), gap);
    EXPECT_EQ(meas[k][1].empty(), gap);
    EXPECT_EQ(meas[k][2].empty(), gap);
    ASSERT_EQ(det[k].size(), 7u);  // frame,t,u,v,size,score,confidence
    EXPECT_EQ(det[k][6].empty(), gap);
    if (!gap) {
      const double c = std::stod(det[k][6]);
      EXPECT_GT(c, 0.0);
      EXPECT_LE(c, 1.0);
    }
    ASSERT_EQ(meas[k].size(), 6u);
  }
  EXPECT_GT(gaps, 20u);
  EXPECT_LT(gaps, 180u);
  const json s = json::parse(slurp(dir_ / "out" / "summary.json"));
  EXPECT_EQ(s["gaps"], gaps);
  const Result f = run(kFilter + " out/measurements.csv -o filtered -q");
  EXPECT_EQ(f.code, 0) << f.err;
}

TEST_F(Ingest, BadInputsFailWithOneLineAndWriteNothing) {
  simulate();
  const std::string yaml = slurp(dir_ / "sim.yaml");
  {
    std::ofstream(dir_ / "cut.avi", std::ios::binary)
        << slurp(dir_ / "sim.avi").substr(0, fs::file_size(dir_ / "sim.avi") / 2);
    std::string no_k = yaml.substr(0, yaml.find("camera_matrix"));
    std::ofstream(dir_ / "no_k.yaml") << no_k;
    std::string wrong = yaml;
    wrong.replace(wrong.find("image_width: 640"), 16, "image_width: 800");
    std::ofstream(dir_ / "wrong_size.yaml") << wrong;
    std::ofstream(dir_ / "not_video.avi") << "hello\n";
    // The video runs 0..7.96 s.
    std::ofstream(dir_ / "short.csv") << "t,pe,pn,pu,roll,pitch,yaw\n"
                                         "1,0,-60,0,0,9.5,90\n5,0,-60,0,0,9.5,90\n";
    std::ofstream times(dir_ / "times.txt");
    for (int k = 0; k < 200; ++k)
      times << 20 + 0.04 * k << "\n";
    std::ofstream(dir_ / "bad.csv") << "t,pe,pn,pu,roll,pitch,yaw\n0,0,-60,0,0,9.5,ninety\n";
  }
  const std::string moving = " --calib sim.yaml --plane-height 10 --pose ";
  const std::string proj = " --camera-pose " + kPose + " --plane-height 10";
  const std::vector<Refused> cases = {
      {"absent.avi -o out", "absent.avi: cannot be read", 1},
      {"not_video.avi -o out", "not_video.avi: not a video", 1},
      {"cut.avi -o out", "cut.avi: truncated", 1},
      {"sim.avi -o out --calib no_k.yaml" + proj, "camera_matrix: missing", 1},
      {"sim.avi -o out --calib wrong_size.yaml" + proj, "is not the calibration's 800x480", 1},
      {"sim.avi -o out --calib sim.yaml", "needs all of --calib, --camera-pose", 2},
      {"sim.avi -o out" + moving + "short.csv",
       "short.csv: pose log covers 1.0..5.0 s but the video runs 0.0..7.96 s", 1},
      {"sim.avi -o out --fps 25 --start 3" + moving + "short.csv",
       "short.csv: pose log covers 1.0..5.0 s but the video runs 3.0..10.96 s", 1},
      {"sim.avi -o out --timestamps times.txt" + moving + "short.csv",
       "short.csv: pose log covers 1.0..5.0 s but the video runs 20.0..27.96 s", 1},
      {"sim.avi -o out" + moving + "bad.csv", "bad.csv:2:7: expected a number for yaw", 1},
      {"sim.avi -o out" + moving + "absent.csv", "absent.csv: cannot be read", 1},
      {"sim.avi -o out" + moving + "short.csv --camera-pose " + kPose, "give one", 2},
      {"sim.avi -o out" + moving + "short.csv --mount 1,2", "mount: expected 3", 2},
      {"sim.avi -o out --mask 1,2,3", "mask: expected 4", 2},
      {"sim.avi -o out --mask 0,0,640,480 --pixel-sigma auto --calib sim.yaml" + proj,
       "sim.avi: too few runs of 5 consecutive detections", 1},
      {"sim.avi -o out --pixel-sigma abc --calib sim.yaml" + proj, "pixel-sigma: 'abc'", 2},
      {"sim.avi -o out --size-sigma 0 --calib sim.yaml" + proj, "size-sigma: must be positive", 2},
      {"sim.avi -o out --calib sim.yaml --target-size 1" + proj, "give one (the target on a plane",
       2},
      {"sim.avi -o out --calib sim.yaml --camera-pose " + kPose + " --target-size -1",
       "target-size: must be positive", 2},
      {"sim.avi -o out --calib sim.yaml --mount 0,0,5" + proj, "a fixed --camera-pose gives", 2},
      {"sim.avi -o out --detector nope", "--detector", 2},
      {"sim.avi -o out --max-area 0", "max-area", 2},
      {"sim.avi -o sim.avi", "sim.avi", 1},
  };
  expect_refused(cases);
  EXPECT_EQ(slurp(dir_ / "sim.yaml"), yaml);
}

TEST_F(Ingest, ColorAndMotionDetectorsFindTheSphere) {
  simulate();
  for (const std::string& args :
       {std::string("--detector color --hsv-min 5,150,150 --hsv-max 25,255,255"),
        std::string("--detector motion")}) {
    fs::remove_all(dir_ / "out");
    const Result r = run(kIngest + " sim.avi -o out -q " + args);
    ASSERT_EQ(r.code, 0) << args << ": " << r.err;
    const json s = json::parse(slurp(dir_ / "out" / "summary.json"));
    // MOG2 needs a few frames to learn the sky.
    EXPECT_GE(s["detections"].get<int>(), 190) << args;
  }
}

TEST_F(Ingest, OverlayVideoHasEveryFrame) {
  simulate();
  const Result r = run(kIngest + " sim.avi -o out -q --overlay");
  ASSERT_EQ(r.code, 0) << r.err;
  cv::VideoCapture overlay((dir_ / "out" / "overlay.avi").string());
  ASSERT_TRUE(overlay.isOpened());
  int frames = 0;
  for (cv::Mat f; overlay.read(f); ++frames)
    EXPECT_EQ(f.size(), cv::Size(640, 480));
  EXPECT_EQ(frames, 200);
  for (const auto& entry : fs::directory_iterator(dir_ / "out"))  // no temporaries left
    EXPECT_NE(entry.path().filename().string()[0], '.') << entry.path();
  // A failure after the overlay began (times run out at frame 3) leaves nothing.
  std::ofstream(dir_ / "short.txt") << "1\n2\n3\n";
  const Result bad = run(kIngest + " sim.avi -o out2 -q --overlay --timestamps short.txt");
  EXPECT_EQ(bad.code, 1);
  EXPECT_FALSE(fs::exists(dir_ / "out2"));
}

TEST_F(Ingest, RealClip4ThroughTheTool) {
  if (!fs::exists(kClip)) GTEST_SKIP() << "no " << kClip;
  const Result r = run(kIngest + " '" + kClip.string() + "' -o out -q --mask 0,0,640,90");
  ASSERT_EQ(r.code, 0) << r.err;
  const json s = json::parse(slurp(dir_ / "out" / "summary.json"));
  EXPECT_EQ(s["frames"], 501);
  EXPECT_GE(s["detections"].get<int>(), 496);
  EXPECT_NEAR(s["time"]["covered"].get<double>(), 20.0, 1e-9);
  EXPECT_EQ(rows(dir_ / "out" / "detections.csv").size(), 501u);
}

TEST_F(Ingest, ConfigTomlRepeatsTheRun) {
  simulate();
  const std::string proj = " --calib sim.yaml --camera-pose " + kPose + " --plane-height 10";
  Result r = run(kIngest + " sim.avi -o a -q --mask 0,0,100,50 --window 20" + proj);
  ASSERT_EQ(r.code, 0) << r.err;
  r = run(kIngest + " sim.avi -o b -q --config a/config.toml");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(slurp(dir_ / "a" / "config.toml"), slurp(dir_ / "b" / "config.toml"));
  EXPECT_EQ(slurp(dir_ / "a" / "detections.csv"), slurp(dir_ / "b" / "detections.csv"));
  EXPECT_EQ(slurp(dir_ / "a" / "measurements.csv"), slurp(dir_ / "b" / "measurements.csv"));
  // Without a projection too (unset settings are left out, not written empty).
  r = run(kIngest + " sim.avi -o c -q");
  ASSERT_EQ(r.code, 0) << r.err;
  r = run(kIngest + " sim.avi -o d -q --config c/config.toml");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(slurp(dir_ / "c" / "detections.csv"), slurp(dir_ / "d" / "detections.csv"));
  EXPECT_FALSE(fs::exists(dir_ / "d" / "measurements.csv"));
  // A fixed camera's config has no mount (one would be refused); a pose
  // log's keeps it, and a run by size replays with it.
  EXPECT_EQ(slurp(dir_ / "a" / "config.toml").find("mount"), std::string::npos);
  simulate("--camera-motion orbit");
  const std::string sized =
      " --calib sim.yaml --pose sim.pose.csv --target-size 1 --size-sigma 0.2";
  r = run(kIngest + " sim.avi -o e -q --mount 0.5,0,0" + sized);
  ASSERT_EQ(r.code, 0) << r.err;
  r = run(kIngest + " sim.avi -o f -q --config e/config.toml");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string config = slurp(dir_ / "e" / "config.toml");
  EXPECT_NE(config.find("mount=\"0.5,0,0\""), std::string::npos) << config;
  EXPECT_NE(config.find("target-size=1"), std::string::npos) << config;
  EXPECT_EQ(config, slurp(dir_ / "f" / "config.toml"));
  EXPECT_EQ(slurp(dir_ / "e" / "measurements.csv"), slurp(dir_ / "f" / "measurements.csv"));
}

TEST_F(Ingest, TimestampFileGivesEachFrameItsTime) {
  simulate();
  {
    std::ofstream t(dir_ / "times.txt");
    t << "# frame times\n";
    for (int k = 0; k < 200; ++k)
      t << 50.0 + 0.04 * k + (k % 2) * 0.003 << "\n";
  }
  Result r = run(kIngest + " sim.avi -o out -q --timestamps times.txt --time-offset -1");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto det = rows(dir_ / "out" / "detections.csv");
  ASSERT_EQ(det.size(), 200u);
  for (int k = 0; k < 200; ++k)
    EXPECT_NEAR(std::stod(det[k][1]), 49.0 + 0.04 * k + (k % 2) * 0.003, 1e-6);
  EXPECT_EQ(json::parse(slurp(dir_ / "out" / "summary.json"))["time"]["source"], "timestamps");

  std::ofstream(dir_ / "short.txt") << "1\n2\n3\n";
  std::ofstream(dir_ / "back.txt") << "1\n2\n1.5\n";
  for (const auto& [file, message] :
       {std::pair{"short.txt", "has 3 times but the video has more frames"},
        std::pair{"back.txt", "back.txt:3:1: time does not increase"}}) {
    r = run(kIngest + " sim.avi -o bad --timestamps " + file);
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "bad"));
  }
}

namespace {

// Frames of DRAWN/overlay.avi that differ from PLAIN/overlay.avi (the same
// run without --track) by more than MJPG's noise within 15 px of the
// detection in PLAIN/detections.csv.
int frames_marked_near_the_detection(const fs::path& plain, const fs::path& drawn) {
  const auto det = rows(plain / "detections.csv");
  cv::VideoCapture a((plain / "overlay.avi").string()), b((drawn / "overlay.avi").string());
  if (!a.isOpened() || !b.isOpened()) return -1;
  int marked = 0;
  cv::Mat fa, fb, diff;
  for (std::size_t k = 0; k < det.size() && a.read(fa) && b.read(fb); ++k) {
    if (det[k][2].empty()) continue;
    cv::absdiff(fa, fb, diff);
    const cv::Point c(int(std::stod(det[k][2])), int(std::stod(det[k][3])));
    const cv::Rect near =
        cv::Rect(c - cv::Point(15, 15), cv::Size(31, 31)) & cv::Rect({}, fa.size());
    double most = 0;
    cv::minMaxLoc(diff(near).reshape(1), nullptr, &most);
    if (most > 60) ++marked;
  }
  return marked;
}

}  // namespace

TEST_F(Ingest, OverlayDrawsTheFilteredTrackOnEveryFrame) {
  simulate();
  const std::string proj = " --calib sim.yaml --camera-pose " + kPose + " --plane-height 10";
  ASSERT_EQ(run(kIngest + " sim.avi -o plain -q --overlay" + proj).code, 0);
  ASSERT_EQ(run(kFilter + " plain/measurements.csv -o filtered -q").code, 0);
  const Result r = run(kIngest + " sim.avi -o out -q --overlay --track filtered" + proj);
  ASSERT_EQ(r.code, 0) << r.err;

  // Every frame is there, with the track drawn near the detection.
  cv::VideoCapture drawn((dir_ / "out" / "overlay.avi").string());
  ASSERT_TRUE(drawn.isOpened());
  int frames = 0;
  for (cv::Mat f; drawn.read(f); ++frames)
    EXPECT_EQ(f.size(), cv::Size(640, 480));
  EXPECT_EQ(frames, 200);
  const int marked = frames_marked_near_the_detection(dir_ / "plain", dir_ / "out");
  // Frame 0 has no track behind it yet (one row, no line).
  EXPECT_GE(marked, 195);

  fs::create_directory(dir_ / "other");
  std::ofstream(dir_ / "other" / "track.csv") << "t,pe,pn\n0,1,2\n";
  std::ofstream(dir_ / "other" / "predictions.csv") << "t,horizon,pe,pn\n";
  std::ofstream(dir_ / "other" / "summary.json") << "{}\n";
  struct Case {
    std::string args, message;
    int code;
  };
  const std::vector<Case> cases = {
      {"--overlay --track filtered --calib sim.yaml", "needs all of --calib", 2},
      {"--overlay --track filtered", "track: needs the projection", 2},
      {"--track filtered" + proj, "give --overlay", 2},
      {"--overlay --track plain" + proj, "plain: not a tsp-filter output folder (no track.csv)", 1},
      {"--overlay --track absent" + proj, "absent: not a folder (expected a tsp-filter output)", 1},
      {"--overlay --track other" + proj,
       "other/track.csv:1: no column 'p_ee' (not a tsp-filter output?)", 1},
  };
  for (const Case& c : cases) {
    const Result e = run(kIngest + " sim.avi -o bad " + c.args);
    EXPECT_EQ(e.code, c.code) << c.args << ": " << e.err;
    EXPECT_EQ(std::count(e.err.begin(), e.err.end(), '\n'), 1) << e.err;
    EXPECT_NE(e.err.find(c.message), std::string::npos) << c.args << ": " << e.err;
    EXPECT_FALSE(fs::exists(dir_ / "bad")) << c.args;
  }
}

TEST_F(Ingest, MovingCameraRoundTripRecoversPixelCentresAndPositions) {
  using namespace tsp::vision;
  for (const std::string motion : {"line", "orbit"}) {
    SCOPED_TRACE(motion);
    simulate("--camera-motion " + motion);
    const Result r = run(kIngest + " sim.avi -o " + motion +
                         " -q --calib sim.yaml --pose sim.pose.csv --plane-height 10");
    ASSERT_EQ(r.code, 0) << r.err;
    const auto truth = rows(dir_ / "sim.csv");
    const auto det = rows(dir_ / motion / "detections.csv");
    const auto meas = rows(dir_ / motion / "measurements.csv");
    ASSERT_EQ(det.size(), 200u);
    ASSERT_EQ(meas.size(), 200u);
    // The log has every frame's time (and one past the last); the camera moves.
    const PoseLog log = read_pose_log(dir_ / "sim.pose.csv");
    ASSERT_EQ(log.rows.size(), 201u);
    double flown = 0;  // 2 m/s over 8 s
    for (std::size_t k = 1; k < log.rows.size(); ++k)
      flown += (log.rows[k].position - log.rows[k - 1].position).norm();
    EXPECT_GT(flown, 15.0);

    const CameraModel cam = read_calibration(dir_ / "sim.yaml");
    double worst_px = 0, worst_ratio = 0;
    for (std::size_t k = 0; k < truth.size(); ++k) {
      const double t = std::stod(det[k][1]);
      const CameraPose pose = camera_pose(*interpolate(log, t), {});
      const Eigen::Vector3d p(std::stod(truth[k][3]), std::stod(truth[k][4]), 10.0);
      const Eigen::Vector2d uv = *project(cam, pose, p);
      ASSERT_FALSE(det[k][2].empty()) << "frame " << k << " not detected";
      const double px = std::hypot(std::stod(det[k][2]) - uv.x(), std::stod(det[k][3]) - uv.y());
      worst_px = std::max(worst_px, px);
      EXPECT_LT(px, 0.5) << "frame " << k;
      const double off = half_pixels_off(meas[k], p.x(), p.y());
      worst_ratio = std::max(worst_ratio, off);
      EXPECT_LT(off, 1.0) << "frame " << k;
    }
    std::printf(
        "moving camera (%s): worst pixel error %.3f px; worst position error %.2f of what "
        "half a pixel allows\n",
        motion.c_str(), worst_px, worst_ratio);
  }
  // The overlay of the orbit's filtered track follows the moving camera: drawn
  // with each frame's pose, it lands on the detection.
  const std::string proj = " --calib sim.yaml --pose sim.pose.csv --plane-height 10";
  ASSERT_EQ(run(kFilter + " orbit/measurements.csv -o filtered -q").code, 0);
  ASSERT_EQ(run(kIngest + " sim.avi -o plain -q --overlay" + proj).code, 0);
  const Result o = run(kIngest + " sim.avi -o drawn -q --overlay --track filtered" + proj);
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_GE(frames_marked_near_the_detection(dir_ / "plain", dir_ / "drawn"), 195);

  // A still camera writes no pose log; an unknown motion is refused.
  fs::remove(dir_ / "sim.pose.csv");
  simulate();
  EXPECT_FALSE(fs::exists(dir_ / "sim.pose.csv"));
  const Result bad = run(kSimulate + " -o x.csv --video x.avi -q --camera-motion spin");
  EXPECT_EQ(bad.code, 2) << bad.err;
  EXPECT_FALSE(fs::exists(dir_ / "x.avi"));
  EXPECT_FALSE(fs::exists(dir_ / "x.pose.csv"));
}

// A by-size measurements.csv row (t,pe,pn,pu,r_ee,r_en,r_nn): the squared
// Mahalanobis distance of its horizontal error from (pe, pn).
double size_fix_nees(const std::vector<std::string>& meas, double pe, double pn) {
  Eigen::Matrix2d R;
  R << std::stod(meas[4]), std::stod(meas[5]), std::stod(meas[5]), std::stod(meas[6]);
  const Eigen::Vector2d e(std::stod(meas[1]) - pe, std::stod(meas[2]) - pn);
  return e.dot(R.inverse() * e);
}

TEST_F(Ingest, RangeFromTheKnownSizePlacesTheTargetIn3D) {
  // The 1 m sphere 60-80 m away is 8-10 px across, from a fixed camera and
  // from one orbiting (moving and turning). No plane: the range comes from
  // the size alone, and the height with it. A size 0.05 px off moves the
  // target about 0.4 m along the ray; the horizontal errors must stay inside
  // the covariance that --size-sigma 0.05 gives (99.9% chi-square bound,
  // 13.8, on every row) and the height within 0.15 m.
  for (const std::string motion : {"still", "orbit"}) {
    SCOPED_TRACE(motion);
    simulate("--camera-motion " + motion);
    const std::string camera =
        motion == "still" ? " --camera-pose " + kPose : std::string(" --pose sim.pose.csv");
    const Result r = run(kIngest + " sim.avi -o " + motion + " -q --calib sim.yaml" + camera +
                         " --target-size 1.0 --size-sigma 0.05");
    ASSERT_EQ(r.code, 0) << r.err;
    const auto truth = rows(dir_ / "sim.csv");
    const auto meas = rows(dir_ / motion / "measurements.csv");
    ASSERT_EQ(meas.size(), truth.size());
    ASSERT_EQ(slurp(dir_ / motion / "measurements.csv").rfind("t,pe,pn,pu,r_ee,r_en,r_nn\n", 0),
              0u);
    double worst_nees = 0, sum_nees = 0, worst_up = 0, worst_m = 0;
    for (std::size_t k = 0; k < truth.size(); ++k) {
      ASSERT_EQ(meas[k].size(), 7u);
      ASSERT_FALSE(meas[k][1].empty()) << "frame " << k << " not placed";
      const double pe = std::stod(truth[k][3]), pn = std::stod(truth[k][4]);
      const double nees = size_fix_nees(meas[k], pe, pn);
      EXPECT_LT(nees, 13.8) << "frame " << k;
      worst_nees = std::max(worst_nees, nees);
      sum_nees += nees;
      worst_m =
          std::max(worst_m, std::hypot(std::stod(meas[k][1]) - pe, std::stod(meas[k][2]) - pn));
      const double up = std::fabs(std::stod(meas[k][3]) - 10.0);
      EXPECT_LT(up, 0.15) << "frame " << k;
      worst_up = std::max(worst_up, up);
    }
    std::printf(
        "range by size (%s camera): worst horizontal error %.3f m, NEES mean %.2f worst %.2f, "
        "worst height error %.3f m\n",
        motion.c_str(), worst_m, sum_nees / truth.size(), worst_nees, worst_up);
    const json s = json::parse(slurp(dir_ / motion / "summary.json"));
    EXPECT_EQ(s["placement"]["by"], "size");
    EXPECT_EQ(s["placed"], 200);
    EXPECT_GT(s["range"]["median"].get<double>(), 50.0);
    EXPECT_LT(s["range"]["median"].get<double>(), 90.0);
    // tsp-filter reads it (pu is an optional column of the contract).
    const Result f = run(kFilter + " " + motion + "/measurements.csv -o " + motion + "-track -q");
    EXPECT_EQ(f.code, 0) << f.err;
    // And tsp-report scores the track against the rendered flight's truth.
    const Result rep = run(kReport + " " + motion + "-track --truth sim.csv --no-plots -q -o " +
                           motion + "-report");
    EXPECT_EQ(rep.code, 0) << rep.err;
    EXPECT_TRUE(fs::exists(dir_ / (motion + "-report") / "summary.csv"));

    // With the detection noise taken from the data the covariance is about
    // right, not just large enough: the NEES mean is near 2 (its 2 dof).
    const Result a = run(kIngest + " sim.avi -o " + motion + "-auto -q --calib sim.yaml" + camera +
                         " --target-size 1.0 --pixel-sigma auto --size-sigma auto");
    ASSERT_EQ(a.code, 0) << a.err;
    const auto fitted = rows(dir_ / (motion + "-auto") / "measurements.csv");
    double auto_nees = 0;
    for (std::size_t k = 0; k < truth.size(); ++k)
      auto_nees += size_fix_nees(fitted[k], std::stod(truth[k][3]), std::stod(truth[k][4]));
    auto_nees /= double(truth.size());
    EXPECT_GT(auto_nees, 1.0);
    EXPECT_LT(auto_nees, 4.0);
    const json sa = json::parse(slurp(dir_ / (motion + "-auto") / "summary.json"));
    const double size_sigma = sa["placement"]["size_sigma"].get<double>();
    EXPECT_TRUE(sa["placement"]["size_sigma_from_data"].get<bool>());
    // The estimate, kept above 0.01 px (a noiseless video would give 0).
    EXPECT_NEAR(size_sigma, std::max(0.01, sa["detection_noise"]["size_px"].get<double>()), 1e-12);
    EXPECT_LT(size_sigma, 0.05);
    std::printf("  auto: pixel sigma %.3f px, size sigma %.4f px, NEES mean %.2f\n",
                sa["placement"]["pixel_sigma"].get<double>(), size_sigma, auto_nees);
  }
  // The track has no height; the overlay draws it at the target's measured
  // one, where the detection is.
  const std::string proj = " --calib sim.yaml --pose sim.pose.csv --target-size 1";
  ASSERT_EQ(run(kIngest + " sim.avi -o plain -q --overlay" + proj).code, 0);
  const Result o = run(kIngest + " sim.avi -o drawn -q --overlay --track orbit-track" + proj);
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_GE(frames_marked_near_the_detection(dir_ / "plain", dir_ / "drawn"), 195);
  const json s = json::parse(slurp(dir_ / "drawn" / "summary.json"));
  EXPECT_EQ(s["overlay_track"], fs::absolute(dir_ / "orbit-track").lexically_normal().string());
}

TEST_F(Ingest, RangeBySizeLeavesATargetCutByTheFrameEdgeUnplaced) {
  // A long lens: the sphere (25-30 px across) leaves the view and comes
  // back. Half a sphere at the edge would look half as wide and twice as far
  // away; such rows are gaps in the measurement log, and the rest are placed.
  simulate("--focal 1500");
  const Result r = run(kIngest + " sim.avi -o out -q --calib sim.yaml --camera-pose " + kPose +
                       " --target-size 1 --size-sigma 0.1");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto truth = rows(dir_ / "sim.csv");
  const auto det = rows(dir_ / "out" / "detections.csv");
  const auto meas = rows(dir_ / "out" / "measurements.csv");
  ASSERT_EQ(meas.size(), truth.size());
  std::size_t detected = 0, placed = 0;
  double worst = 0;
  for (std::size_t k = 0; k < truth.size(); ++k) {
    detected += !det[k][2].empty();
    if (meas[k][1].empty()) continue;
    ++placed;
    worst = std::max(worst, std::hypot(std::stod(meas[k][1]) - std::stod(truth[k][3]),
                                       std::stod(meas[k][2]) - std::stod(truth[k][4])));
  }
  const json s = json::parse(slurp(dir_ / "out" / "summary.json"));
  const std::size_t clipped = s["placement"]["clipped"].get<std::size_t>();
  EXPECT_GT(clipped, 0u);
  EXPECT_EQ(placed + clipped, detected);
  EXPECT_EQ(s["placed"], placed);
  EXPECT_GT(placed, 20u);
  EXPECT_LT(worst, 0.5) << "a clipped target placed too far";
  std::printf("by size, long lens: %zu detected, %zu at the edge not placed, worst error %.3f m\n",
              detected, clipped, worst);
}

// ---------------------------------------------------------------------------
// --detections FILE: another detector's boxes in place of running one.

namespace {

// The rendered flight's truth (sim.csv) as pixels through its camera: frame
// k's target at up = 10 m.
std::vector<Eigen::Vector2d> truth_pixels(const fs::path& dir) {
  const auto truth = rows(dir / "sim.csv");
  const tsp::vision::CameraModel cam = tsp::vision::read_calibration(dir / "sim.yaml");
  const tsp::vision::CameraPose pose{{0, -60, 0}, 90, 9.5, 0};
  std::vector<Eigen::Vector2d> uv;
  for (const auto& row : truth)
    uv.push_back(*tsp::vision::project(
        cam, pose, Eigen::Vector3d(std::stod(row[3]), std::stod(row[4]), 10.0)));
  return uv;
}

std::string fixed6(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6f", x);
  return buf;
}

}  // namespace

TEST_F(Ingest, DetectionsFromTheTruthGiveTheTruthsPositions) {
  // The truth as another detector would give it: a plain CSV of tsp's
  // pixels and a MOT file of 5x5 boxes about the same centres (1-based:
  // bb_left = u + 1.5 - 2.5). Both must come back as those centres and, on
  // the plane, as the truth's positions; without the video (--fps 25, the
  // container's rate) as the same rows.
  simulate();
  const std::vector<Eigen::Vector2d> uv = truth_pixels(dir_);
  ASSERT_EQ(uv.size(), 200u);
  {
    std::ofstream csv(dir_ / "truth.csv"), mot(dir_ / "truth.txt");
    csv << "frame,u,v\n";
    for (std::size_t k = 0; k < uv.size(); ++k) {
      csv << k << "," << fixed6(uv[k].x()) << "," << fixed6(uv[k].y()) << "\n";
      mot << k + 1 << ",1," << fixed6(uv[k].x() - 1) << "," << fixed6(uv[k].y() - 1)
          << ",5,5,1,-1,-1,-1\n";
    }
  }
  const std::string proj = " --calib sim.yaml --camera-pose " + kPose + " --plane-height 10";
  const auto truth = rows(dir_ / "sim.csv");
  for (const std::string file : {"truth.csv", "truth.txt"}) {
    SCOPED_TRACE(file);
    const std::string out = "out-" + file;
    const Result r = run(kIngest + " sim.avi -o " + out + " -q --detections " + file + proj);
    ASSERT_EQ(r.code, 0) << r.err;
    const auto det = rows(dir_ / out / "detections.csv");
    const auto meas = rows(dir_ / out / "measurements.csv");
    ASSERT_EQ(det.size(), 200u);
    ASSERT_EQ(meas.size(), 200u);
    double worst_px = 0, worst_m = 0;
    for (std::size_t k = 0; k < det.size(); ++k) {
      ASSERT_FALSE(det[k][2].empty()) << k;
      worst_px = std::max({worst_px, std::fabs(std::stod(det[k][2]) - uv[k].x()),
                           std::fabs(std::stod(det[k][3]) - uv[k].y())});
      EXPECT_NEAR(std::stod(meas[k][0]), std::stod(truth[k][0]), 1e-6);
      worst_m = std::max(worst_m, std::hypot(std::stod(meas[k][1]) - std::stod(truth[k][3]),
                                             std::stod(meas[k][2]) - std::stod(truth[k][4])));
    }
    EXPECT_LE(worst_px, 0.0005 + 1e-6);  // per axis: 3 decimals of the file's 6
    EXPECT_LT(worst_m, 0.01);            // a thousandth of a pixel is a few mm here
    std::printf("%s through tsp-ingest: worst centre %.4f px, worst position %.4f m\n",
                file.c_str(), worst_px, worst_m);
    const json s = json::parse(slurp(dir_ / out / "summary.json"));
    EXPECT_EQ(s["detector"], "external");
    EXPECT_EQ(s["detections"], 200);
    EXPECT_EQ(s["placed"], 200);
    EXPECT_EQ(s["external_detections"]["format"], file == "truth.csv" ? "csv" : "mot");
    EXPECT_EQ(s["external_detections"]["sizes"], file == "truth.txt");
    // A smooth path without noise: the centre's noise estimate is near 0.
    EXPECT_LT(s["detection_noise"]["u_px"].get<double>(), 0.01);
  }
  // The MOT boxes' size: sqrt(5 * 5), with conf 1.
  EXPECT_NE(slurp(dir_ / "out-truth.txt" / "detections.csv").find(",5.000,1.00,\n"),
            std::string::npos);
  // Without the video: frame k at k / 25 s, the same rows.
  const Result nv = run(kIngest + " -o no-video -q --fps 25 --detections truth.csv" + proj);
  ASSERT_EQ(nv.code, 0) << nv.err;
  EXPECT_TRUE(slurp(dir_ / "no-video" / "detections.csv") ==
              slurp(dir_ / "out-truth.csv" / "detections.csv"));
  EXPECT_TRUE(slurp(dir_ / "no-video" / "measurements.csv") ==
              slurp(dir_ / "out-truth.csv" / "measurements.csv"));
  const json s = json::parse(slurp(dir_ / "no-video" / "summary.json"));
  EXPECT_EQ(s["time"]["source"], "fps");
  EXPECT_EQ(s["frame_size"], json::array({640, 480}));  // the calibration's
  EXPECT_FALSE(s["external_detections"]["video"].get<bool>());
  EXPECT_EQ(s["input"], fs::absolute(dir_ / "truth.csv").lexically_normal().string());
  // Its config.toml repeats it, without a video too.
  EXPECT_EQ(
      slurp(dir_ / "no-video" / "config.toml")
          .rfind("# tsp-ingest settings of the run on truth.csv (no video)\n# repeat it with: "
                 "tsp-ingest -o OUTDIR --config config.toml\n",
                 0),
      0u);
  const Result again = run(kIngest + " -o again -q --config no-video/config.toml");
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_TRUE(slurp(dir_ / "again" / "measurements.csv") ==
              slurp(dir_ / "no-video" / "measurements.csv"));
}

TEST_F(Ingest, ItsOwnDetectionsReadBackGiveTheSameRun) {
  // tsp's detections.csv is a plain CSV of centres and sizes: fed back, the
  // run after detection (timing, placement by size, the noise estimate)
  // must be the detector's run again.
  simulate();
  const std::string proj = " --calib sim.yaml --camera-pose " + kPose +
                           " --target-size 1 --pixel-sigma auto --size-sigma auto";
  ASSERT_EQ(run(kIngest + " sim.avi -o blob -q" + proj).code, 0);
  const Result r = run(kIngest + " sim.avi -o back -q --detections blob/detections.csv" + proj);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(slurp(dir_ / "back" / "detections.csv") == slurp(dir_ / "blob" / "detections.csv"));
  const auto a = rows(dir_ / "blob" / "measurements.csv");
  const auto b = rows(dir_ / "back" / "measurements.csv");
  ASSERT_EQ(a.size(), 200u);
  ASSERT_EQ(b.size(), a.size());
  // The file's centres are rounded to 1/1000 px: the positions within a
  // centimetre, the covariance (from the noise estimated on them) within 2%.
  for (std::size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(a[k][1].empty(), b[k][1].empty()) << k;
    if (a[k][1].empty()) continue;
    EXPECT_EQ(a[k][0], b[k][0]);
    for (int c = 1; c <= 3; ++c)
      EXPECT_NEAR(std::stod(a[k][c]), std::stod(b[k][c]), 0.01) << k << "," << c;
    for (int c = 4; c <= 6; ++c)
      EXPECT_NEAR(std::stod(a[k][c]), std::stod(b[k][c]), 0.02 * std::fabs(std::stod(a[k][c])))
          << k << "," << c;
  }
  const json sa = json::parse(slurp(dir_ / "blob" / "summary.json"));
  const json sb = json::parse(slurp(dir_ / "back" / "summary.json"));
  EXPECT_EQ(sa["placed"], sb["placed"]);
  EXPECT_NEAR(sa["range"]["median"].get<double>(), sb["range"]["median"].get<double>(), 0.01);
  EXPECT_NEAR(sa["detection_noise"]["size_px"].get<double>(),
              sb["detection_noise"]["size_px"].get<double>(), 0.002);
}

TEST_F(Ingest, OverlayMarksTheFilesDetections) {
  // Detections 60 px right of the sphere, where no detector sees anything,
  // against the same 60 px left of it: the two overlays (the same encoder
  // on the same frames) differ where the file puts each mark, on every frame.
  simulate();
  const std::vector<Eigen::Vector2d> uv = truth_pixels(dir_);
  for (const int side : {60, -60}) {
    std::ofstream csv(dir_ / ("beside" + std::to_string(side) + ".csv"));
    csv << "frame,u,v,w,h,score\n";
    for (std::size_t k = 0; k < uv.size(); ++k)
      csv << k << "," << fixed6(uv[k].x() + side) << "," << fixed6(uv[k].y()) << ",6,6,0.5\n";
  }
  for (const std::string side : {"60", "-60"}) {
    const Result r = run(kIngest + " sim.avi -o out" + side + " -q --overlay --detections beside" +
                         side + ".csv");
    ASSERT_EQ(r.code, 0) << r.err;
  }
  cv::VideoCapture right((dir_ / "out60" / "overlay.avi").string());
  cv::VideoCapture left((dir_ / "out-60" / "overlay.avi").string());
  ASSERT_TRUE(right.isOpened() && left.isOpened());
  int frames = 0, marked = 0;
  cv::Mat a, b, diff;
  // How much the two overlays differ in a 13 px square about p.
  auto change_near = [&](const Eigen::Vector2d& p) {
    const cv::Rect near = cv::Rect(int(p.x()) - 6, int(p.y()) - 6, 13, 13) & cv::Rect({}, a.size());
    double most = 0;
    if (near.area() > 0) cv::minMaxLoc(diff(near).reshape(1), nullptr, &most);
    return most;
  };
  for (; right.read(a) && left.read(b); ++frames) {
    cv::absdiff(a, b, diff);
    const Eigen::Vector2d p = uv[std::size_t(frames)];
    marked += change_near(p + Eigen::Vector2d(60, 0)) > 60 &&
              change_near(p - Eigen::Vector2d(60, 0)) > 60;
  }
  EXPECT_EQ(frames, 200);
  EXPECT_GE(marked, 195);
}

TEST_F(Ingest, YoloLabelsWithoutAVideo) {
  // A YOLO run's folder of labels, 1-based, for a 640x480 video at 10 fps:
  // frame 2's file missing (a gap), two classes on frame 1.
  fs::create_directory(dir_ / "labels");
  std::ofstream(dir_ / "labels" / "clip_1.txt")
      << "0 0.5 0.25 0.1 0.2 0.8\n2 0.1 0.1 0.05 0.05 0.9\n";
  std::ofstream(dir_ / "labels" / "clip_3.txt") << "0 0.25 0.5 0.05 0.05 0.7\n";
  const Result r = run(kIngest +
                       " -o out -q --detections labels --detections-class 0 --frame-size 640x480 "
                       "--fps 10 --start 5");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(slurp(dir_ / "out" / "detections.csv"),
            "frame,t,u,v,size,score,confidence\n"        // no confidence: tsp judged none
            "0,5.000000,319.500,119.500,78.384,0.80,\n"  // 0.5*640-0.5, 0.25*480-0.5, sqrt(64*96)
            "1,5.100000,,,,,\n"
            "2,5.200000,159.500,239.500,27.713,0.70,\n");  // sqrt(32*24)
  const json s = json::parse(slurp(dir_ / "out" / "summary.json"));
  EXPECT_EQ(s["frames"], 3);
  EXPECT_EQ(s["external_detections"]["format"], "yolo");
  EXPECT_EQ(s["external_detections"]["chosen"],
            "the highest confidence box of class 0 in each frame");
}

TEST_F(Ingest, BadDetectionsFailWithOneLineAndWriteNothing) {
  simulate();
  {
    std::ofstream(dir_ / "past.txt") << "1,1,100,100,5,5,1\n201,1,100,100,5,5,1\n";
    std::ofstream(dir_ / "points.csv") << "frame,u,v\n0,100,100\n";
    std::ofstream(dir_ / "bad.csv") << "frame,u,v\n0,100,100\n1,abc,100\n";
    std::ofstream(dir_ / "outside.csv") << "frame,u,v\n0,100,100\n1,100,480\n";
    std::ofstream(dir_ / "times.txt") << "0\n0.1\n0.2\n";
    std::ofstream(dir_ / "four.csv") << "frame,u,v\n0,1,1\n3,1,1\n";
    fs::create_directory(dir_ / "labels");
    std::ofstream(dir_ / "labels" / "1.txt") << "0 0.5 0.5 0.1 0.1\n";
  }
  const std::string proj = " --calib sim.yaml --camera-pose " + kPose;
  const std::vector<Refused> cases = {
      {"sim.avi -o out --detections past.txt",
       "past.txt:2:1: frame 201 is past the video's end (200 frames in sim.avi)", 1},
      {"sim.avi -o out --detections bad.csv", "bad.csv:3:2: expected a number for u, got 'abc'", 1},
      {"sim.avi -o out --detections outside.csv",
       "outside.csv:3:2: the centre 100,480 px lies outside the 640x480 frame", 1},
      {"sim.avi -o out --detections points.csv --target-size 1" + proj,
       "points.csv: points without a size", 1},
      {"sim.avi -o out --detections absent.csv", "absent.csv: cannot be read", 1},
      {"-o out", "VIDEO is required (or --detections FILE)", 2},
      {"-o out --detections points.csv", "fps: without a video, give --fps", 2},
      {"-o out --detections points.csv --fps 25 --overlay", "overlay: draws on the video's", 2},
      {"-o out --detections points.csv --fps 25 --benchmark", "benchmark:", 2},
      {"-o out --detections labels --fps 25", "frame-size: YOLO's normalised boxes need", 2},
      {"-o labels --detections labels --fps 25 --frame-size 640x480", "is the --detections folder",
       2},
      {"sim.avi -o out --detections points.csv --frame-size 640x480",
       "frame-size: for --detections", 2},
      {"-o out --detections four.csv --timestamps times.txt",
       "four.csv:3:1: frame 3 is past the last of the 3 times in times.txt", 1},
      {"-o out --detections points.csv --fps 25 --frame-size 320x240 --plane-height 10" + proj,
       "points.csv: frame size 320x240 (--frame-size) is not the calibration's 640x480", 1},
      {"sim.avi -o out --detections-id 3", "detections-id: for --detections FILE", 2},
      {"sim.avi -o out --detections points.csv --detections-id 3",
       "detections-id: picks a track of a MOT file", 2},
      {"sim.avi -o out --detections points.csv --detections-format xml",
       "--detections-format: xml not in {mot,yolo,csv}", 2},
      {"sim.avi -o out --detections points.csv --mask 0,0,10,10", "mask: masks the detector's", 2},
  };
  expect_refused(cases);
  EXPECT_TRUE(fs::exists(dir_ / "labels" / "1.txt"));
}
