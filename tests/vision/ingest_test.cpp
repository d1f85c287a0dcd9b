// tsp-ingest end to end: a video rendered by tsp-simulate (a sphere on a
// known path, a known camera) goes through the tool and comes back as pixel
// centres and positions; bad inputs fail with one line and write nothing.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/videoio.hpp>

#include "../support/tool_runner.hpp"
#include "vision/camera.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const std::string kIngest = std::string(TSP_BINARY_DIR) + "/apps/tsp-ingest/tsp-ingest";
const std::string kSimulate = std::string(TSP_BINARY_DIR) + "/apps/tsp-simulate/tsp-simulate";
const std::string kFilter = std::string(TSP_BINARY_DIR) + "/apps/tsp-filter/tsp-filter";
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
  tsp::testing::Scratch scratch_{"tsp-ingest-test"};
  const fs::path& dir_ = scratch_.work();
};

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
    // The position error against what half a pixel allows there: R is
    // sigma^2 J J^T with sigma 0.5 px, so sqrt(largest eigenvalue of R) is
    // how far half a pixel moves the point at most.
    Eigen::Matrix2d R;
    R << std::stod(meas[k][3]), std::stod(meas[k][4]), std::stod(meas[k][4]), std::stod(meas[k][5]);
    const double half_px_m =
        std::sqrt(Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(R).eigenvalues().maxCoeff());
    const double err = std::hypot(std::stod(meas[k][1]) - p.x(), std::stod(meas[k][2]) - p.y());
    worst_ratio = std::max(worst_ratio, err / half_px_m);
    EXPECT_LT(err, half_px_m) << "frame " << k;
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
    ASSERT_EQ(det[k].size(), 6u);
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
  struct Case {
    std::string args, message;
    int code;
  };
  const std::vector<Case> cases = {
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
      {"sim.avi -o out" + moving + "bad.csv", "bad.csv:2:17: expected a number for yaw", 1},
      {"sim.avi -o out" + moving + "absent.csv", "absent.csv: cannot be read", 1},
      {"sim.avi -o out" + moving + "short.csv --camera-pose " + kPose, "give one", 2},
      {"sim.avi -o out" + moving + "short.csv --mount 1,2", "mount: expected 3", 2},
      {"sim.avi -o out --mask 1,2,3", "mask: expected 4", 2},
      {"sim.avi -o out --detector nope", "--detector", 2},
      {"sim.avi -o out --max-area 0", "max-area", 2},
      {"sim.avi -o sim.avi", "sim.avi", 1},
  };
  for (const Case& c : cases) {
    const Result r = run(kIngest + " " + c.args);
    EXPECT_EQ(r.code, c.code) << c.args << ": " << r.err;
    EXPECT_EQ(r.err.rfind("tsp-ingest: error: ", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << ": " << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "out")) << c.args;
  }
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
  EXPECT_FALSE(fs::exists(dir_ / "out" / ".overlay.partial.avi"));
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
