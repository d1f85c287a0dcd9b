// The camera model: calibration files, projection and its inverse onto a
// plane, and the covariance carried from pixels to metres.

#include <gtest/gtest.h>

#include <unistd.h>
#include <Eigen/Dense>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.hpp"
#include "vision/camera.hpp"

namespace fs = std::filesystem;
using tsp::vision::CameraModel;
using tsp::vision::CameraPose;

namespace {

CameraModel camera(std::vector<double> distortion = {-0.05, 0.01, 0, 0, 0}) {
  CameraModel cam;
  cam.K = cv::Matx33d(600, 0, 319.5, 0, 600, 239.5, 0, 0, 1);
  cam.distortion = std::move(distortion);
  cam.size = {640, 480};
  return cam;
}

struct TempDir {
  fs::path path = fs::temp_directory_path() / ("tsp_camera_test_" + std::to_string(::getpid()));
  TempDir() { fs::create_directories(path); }
  ~TempDir() { fs::remove_all(path); }
};

void spit(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
}

/// Writes `text` to `path` and reads it as a calibration: the InputError's
/// message, or "" when it reads.
std::string calibration_error(const fs::path& path, const std::string& text) {
  spit(path, text);
  try {
    tsp::vision::read_calibration(path);
  } catch (const tsp::InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(CameraPose, AxesFollowYawPitchRoll) {
  CameraPose pose;
  pose.yaw_deg = 90;  // looking north
  const Eigen::Matrix3d R = pose.R_w_c();
  EXPECT_TRUE(R.col(2).isApprox(Eigen::Vector3d(0, 1, 0), 1e-12));   // forward = north
  EXPECT_TRUE(R.col(0).isApprox(Eigen::Vector3d(1, 0, 0), 1e-12));   // right = east
  EXPECT_TRUE(R.col(1).isApprox(Eigen::Vector3d(0, 0, -1), 1e-12));  // down = -up
  pose.pitch_deg = 30;
  EXPECT_NEAR(pose.R_w_c().col(2).z(), 0.5, 1e-12);  // pitched up
}

TEST(CameraModel, PlaneFixInvertsTheProjection) {
  const CameraModel cam = camera();
  CameraPose pose{{0, -60, 1.5}, 90, 9.5, 2.0};
  for (const Eigen::Vector3d& p :
       {Eigen::Vector3d(0, 0, 10), Eigen::Vector3d(-18, 7, 10), Eigen::Vector3d(20, -9, 10)}) {
    const auto uv = tsp::vision::project(cam, pose, p);
    ASSERT_TRUE(uv);
    const auto fix = tsp::vision::place_on_plane(cam, pose, 10.0, *uv, {0.5});
    ASSERT_TRUE(fix);
    EXPECT_NEAR(fix->p.x(), p.x(), 1e-6);
    EXPECT_NEAR(fix->p.y(), p.y(), 1e-6);
    EXPECT_NEAR(fix->range, (p - pose.position).norm(), 1e-6);
  }
}

TEST(CameraModel, CovarianceIsTheJacobianSandwich) {
  // Without distortion the Jacobian has a closed form: the point moves by
  // range / (f cos) along the plane; check R against moving the pixel.
  const CameraModel cam = camera({0, 0, 0, 0, 0});
  CameraPose pose{{0, -60, 0}, 90, 9.5, 0};
  const Eigen::Vector2d uv(400, 200);
  const auto fix = tsp::vision::place_on_plane(cam, pose, 10.0, uv, {0.5});
  ASSERT_TRUE(fix);
  Eigen::Matrix2d J;
  for (int k = 0; k < 2; ++k) {
    Eigen::Vector2d d = Eigen::Vector2d::Zero();
    d[k] = 1e-3;
    const auto a = tsp::vision::place_on_plane(cam, pose, 10.0, uv + d, {0.5});
    const auto b = tsp::vision::place_on_plane(cam, pose, 10.0, uv - d, {0.5});
    J.col(k) = (a->p - b->p).head<2>() / 2e-3;
  }
  const Eigen::Matrix2d R = 0.25 * J * J.transpose();
  EXPECT_TRUE(fix->R().isApprox(R, 1e-4)) << fix->R() << "\n" << R;
  EXPECT_EQ(fix->P(0, 1), fix->P(1, 0));
  EXPECT_GT(fix->R().determinant(), 0);
}

TEST(CameraModel, NoFixWhenTheRayMissesThePlane) {
  const CameraModel cam = camera();
  CameraPose pose{{0, 0, 0}, 90, 0, 0};
  // Below the horizon (v > cy) a level camera looks down: a plane above is
  // never met.
  EXPECT_FALSE(tsp::vision::place_on_plane(cam, pose, 10.0, {320, 400}, {0.5}));
  EXPECT_TRUE(tsp::vision::place_on_plane(cam, pose, 10.0, {320, 100}, {0.5}));
}

TEST(Calibration, ReadsWhatItWritesAndNamesAMissingField) {
  TempDir dir;
  const CameraModel cam = camera();
  spit(dir.path / "c.yaml", tsp::vision::calibration_yaml(cam));
  const CameraModel back = tsp::vision::read_calibration(dir.path / "c.yaml");
  EXPECT_EQ(back.size, cam.size);
  EXPECT_EQ(back.distortion, cam.distortion);
  EXPECT_EQ(cv::norm(cv::Mat(back.K), cv::Mat(cam.K)), 0.0);

  spit(dir.path / "no_dist.yaml",
       "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\n"
       "camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
       "   data: [ 600., 0., 319.5, 0., 600., 239.5, 0., 0., 1. ]\n");
  try {
    tsp::vision::read_calibration(dir.path / "no_dist.yaml");
    FAIL() << "no error";
  } catch (const tsp::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("distortion_coefficients: missing"), std::string::npos)
        << e.what();
  }
  spit(dir.path / "c.json",
       R"({"image_width": 640, "image_height": 480,
           "camera_matrix": {"type_id": "opencv-matrix", "rows": 3, "cols": 3, "dt": "d",
                             "data": [600, 0, 319.5, 0, 600, 239.5, 0, 0, 1]},
           "distortion_coefficients": {"type_id": "opencv-matrix", "rows": 1, "cols": 5,
                                       "dt": "d", "data": [0, 0, 0, 0, 0]}})");
  EXPECT_EQ(tsp::vision::read_calibration(dir.path / "c.json").size, cv::Size(640, 480));
  spit(dir.path / "junk.yaml", "this is: [not, a calibration\n");
  EXPECT_THROW(tsp::vision::read_calibration(dir.path / "junk.yaml"), tsp::InputError);
  EXPECT_THROW(tsp::vision::read_calibration(dir.path / "absent.yaml"), tsp::InputError);
}

TEST(CameraModel, SizeFixOnTheAxisIsTheClosedForm) {
  // A pinhole camera looking east; a 1 m sphere 60 m ahead on the axis has
  // angular radius asin(1/120) and images as a disc 2 f tan of that across.
  const CameraModel cam = camera({0, 0, 0, 0, 0});
  const CameraPose pose{{0, 0, 10}, 0, 0, 0};
  const double f = 600, D = 1.0, range = 60.0;
  const double a = std::asin(0.5 * D / range), s = 2 * f * std::tan(a);
  const double sigma_px = 0.5, sigma_size = 0.3;
  const auto fix =
      tsp::vision::place_by_size(cam, pose, D, {319.5, 239.5}, s, {sigma_px, sigma_size});
  ASSERT_TRUE(fix);
  EXPECT_NEAR(fix->p.x(), range, 1e-6);
  EXPECT_NEAR(fix->p.y(), 0.0, 1e-9);
  EXPECT_NEAR(fix->p.z(), 10.0, 1e-9);
  EXPECT_NEAR(fix->range, range, 1e-6);
  // Along the axis only the size moves the point: d range / d s from
  // range = D / (2 sin(atan(s / 2f))). Across it the centre: range / f per
  // pixel, to the south for a pixel to the right.
  const double da_ds = 1.0 / (2 * f) / (1 + std::pow(s / (2 * f), 2));
  const double dr_ds = -D * std::cos(a) / (2 * std::sin(a) * std::sin(a)) * da_ds;
  EXPECT_NEAR(std::sqrt(fix->P(0, 0)), std::fabs(dr_ds) * sigma_size, 1e-4 * std::fabs(dr_ds));
  EXPECT_NEAR(std::sqrt(fix->P(1, 1)), range / f * sigma_px, 1e-4 * range / f);
  EXPECT_NEAR(std::sqrt(fix->P(2, 2)), range / f * sigma_px, 1e-4 * range / f);
  EXPECT_NEAR(fix->P(0, 1), 0.0, 1e-9);
  EXPECT_TRUE(fix->R().isApprox(fix->P.topLeftCorner<2, 2>()));
  // Twice the size, half the range; no size, no fix.
  EXPECT_NEAR(tsp::vision::place_by_size(cam, pose, D, {319.5, 239.5}, 2 * s, {})->range, range / 2,
              0.01);
  EXPECT_FALSE(tsp::vision::place_by_size(cam, pose, D, {319.5, 239.5}, 0.0, {}));
}

TEST(CameraModel, CovarianceCarriesTheCameraPoseAndPlaneHeightUncertainty) {
  // A pinhole camera on the ground looking straight up at a plane 50 m up:
  // pixel u goes south, v east, both H / f metres per pixel. Tilting the
  // camera by d about east or north moves the point H tan(d) across; about
  // up, not at all. Shifting the camera across moves the point with it; up,
  // not at all. The plane's height does not move a point straight above, and
  // moves one 0.2 off the axis by 0.2 times its change.
  const CameraModel cam = camera({0, 0, 0, 0, 0});
  const CameraPose up{{0, 0, 0}, 0, 90, 0};
  const double H = 50, f = 600, deg = M_PI / 180;
  tsp::vision::PlacementNoise noise{
      .pixel = 0.5, .attitude_deg = 0.2, .position = 0.3, .height = 2.0};
  const auto centre = tsp::vision::place_on_plane(cam, up, H, {319.5, 239.5}, noise);
  ASSERT_TRUE(centre);
  EXPECT_NEAR(centre->p.head<2>().norm(), 0.0, 1e-9);
  const double across = std::pow(H * 0.5 / f, 2) + std::pow(H * 0.2 * deg, 2) + 0.3 * 0.3;
  EXPECT_NEAR(centre->P(0, 0), across, 1e-6 * across);
  EXPECT_NEAR(centre->P(1, 1), across, 1e-6 * across);
  EXPECT_NEAR(centre->P(0, 1), 0.0, 1e-9);

  const auto off =
      tsp::vision::place_on_plane(cam, up, H, {319.5 + 120, 239.5}, {.pixel = 0.5, .height = 2.0});
  ASSERT_TRUE(off);
  EXPECT_NEAR(off->p.y(), -0.2 * H, 1e-9);  // 120 px right of the centre: south
  const double pixel = std::pow(H * 0.5 / f, 2);
  EXPECT_NEAR(off->P(0, 0), pixel, 1e-6 * pixel);
  EXPECT_NEAR(off->P(1, 1), pixel + std::pow(0.2 * 2.0, 2), 1e-6);

  // By size, looking east at a 1 m target 60 m ahead: a turn about up moves
  // it 60 d north; a shift moves it with the camera; the range stays.
  const CameraPose east{{0, 0, 10}, 0, 0, 0};
  const double s = 2 * f * std::tan(std::asin(0.5 / 60));
  const auto sized = tsp::vision::place_by_size(
      cam, east, 1.0, {319.5, 239.5}, s,
      {.pixel = 1e-9, .size = 1e-9, .attitude_deg = 0.2, .position = 0.3});
  ASSERT_TRUE(sized);
  EXPECT_NEAR(sized->P(0, 0), 0.09, 1e-6);
  EXPECT_NEAR(sized->P(1, 1), 0.09 + std::pow(60 * 0.2 * deg, 2), 1e-6);
  EXPECT_NEAR(sized->P(2, 2), 0.09 + std::pow(60 * 0.2 * deg, 2), 1e-6);
}

// Found by fuzzing (tests/fuzz/corpus/calibration/garbled_size.yaml): a
// matrix size OpenCV misreads had it allocate 48 GB for the 3x3 camera
// matrix. Sizes are checked as written, before anything is allocated.
TEST(Calibration, AMatrixSizeIsCheckedBeforeItIsRead) {
  TempDir dir;
  const auto error_of = [&](const std::string& text) {
    return calibration_error(dir.path / "c.yaml", text);
  };
  const std::string file = (dir.path / "c.yaml").string();
  const auto yaml = [](const std::string& k_size, const std::string& d_size) {
    return "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\n"
           "camera_matrix: !!opencv-matrix\n" +
           k_size +
           "   dt: d\n   data: [ 600., 0., 319.5, 0., 600., 239.5, 0., 0., 1. ]\n"
           "distortion_coefficients: !!opencv-matrix\n" +
           d_size + "   dt: d\n   data: [ -0.1, 0.01, 0.001, -0.002, 0. ]\n";
  };
  const std::string k33 = "   rows: 3\n   cols: 3\n", d15 = "   rows: 1\n   cols: 5\n";
  EXPECT_EQ(error_of(yaml(k33, d15)), "");
  // The fuzzer's file: "cols:$3", which OpenCV read as a size it then
  // allocated; to YAML it is a key without a value, and "dt" on line 8
  // (column 6, its colon) cannot follow it.
  EXPECT_EQ(error_of(yaml("   rows: 3\n   cols:$3\n", d15)),
            file + ":8:6: not a calibration (YAML, JSON or XML): illegal map value");
  // The errors point at the matrix: line 5, column 16, where its tag starts.
  EXPECT_EQ(error_of(yaml("   rows: 3\n   cols: 1000000000\n", d15)),
            file + ":5:16: calibration field camera_matrix: expected a 3x3 matrix");
  EXPECT_EQ(error_of(yaml("   rows: -3\n   cols: 3\n", d15)),
            file + ":5:16: calibration field camera_matrix: expected a 3x3 matrix");
  EXPECT_EQ(error_of(yaml("   rows: 3\n   cols: 99999999999999999999\n", d15)),
            file +
                ":7:10: calibration field camera_matrix: expected a 3x3 matrix, got "
                "'99999999999999999999'");
  EXPECT_EQ(
      error_of(yaml(k33, "   rows: 100000\n   cols: 100000\n")),
      file +
          ":10:26: calibration field distortion_coefficients: expected 4, 5, 8, 12 or 14 values");
  // XML writes its sizes as numbers too.
  EXPECT_EQ(error_of("<?xml version=\"1.0\"?>\n<opencv_storage>\n<image_width>640</image_width>\n"
                     "<image_height>480</image_height>\n<camera_matrix type_id=\"opencv-matrix\">"
                     "<rows>3</rows><cols>3</cols><dt>d</dt>\n<data>600. 0. 319.5 0. 600. 239.5 0. "
                     "0. 1.</data></camera_matrix>\n<distortion_coefficients "
                     "type_id=\"opencv-matrix\"><rows>1</rows><cols>4</cols><dt>d</dt>\n<data>0. "
                     "0. 0. 0.</data></distortion_coefficients>\n</opencv_storage>\n"),
            "");
}

// Found by fuzzing (tests/fuzz/corpus/calibration/garbled_header.yaml):
// OpenCV's YAML parser threw std::length_error on this file's garbled
// header, which no tool caught as bad input. yaml-cpp, which reads YAML
// now, says where it stopped: line 15 ("   dt: d" after a second "cols").
TEST(Calibration, AGarbledHeaderIsNotACalibration) {
  TempDir dir;
  const fs::path path = dir.path / "c.yaml";
  const std::string garbled(
      "%YAML:1.nts: !!open_width: 640\n"
      "image_height: 480\n"
      "camera_matrix: !!opencv-matrix\n"
      "   rows: 3\n"
      "   cols: 3\n"
      "   dt: d\n"
      "   data: [ 600., 0., 319.5, 0., 600., 239.5, 0., 0., 1. ]\n"
      "dist\xf5"
      "ortion_coefficients: !!opencv-matrix\n"
      "   rows: 1\n"
      "   cols: 5\n"
      "   dt: d\n"
      "   : 3\n"
      "   cols: 3\n"
      "   dt: d\n"
      "   data: , 0. ]\n");
  EXPECT_EQ(calibration_error(path, garbled),
            path.string() + ":15:10: not a calibration (YAML, JSON or XML): end of map not found");
}

// Found by fuzzing (tests/fuzz/corpus/calibration/nul_in_xml_declaration.xml):
// OpenCV's XML parser dereferenced a null pointer on NUL bytes in the XML
// declaration, so tsp-ingest crashed; a text format with a NUL byte is now
// refused before OpenCV sees it.
TEST(Calibration, ANulByteIsRefusedBeforeOpenCVParsesTheFile) {
  TempDir dir;
  const fs::path path = dir.path / "c.xml";
  EXPECT_EQ(calibration_error(
                path, "<?xml version=" + std::string(27, '\0') + "\"1.0\"?>\n<ope%YAMLncv_sto:r"),
            path.string() + ": not a calibration (YAML, JSON or XML): a NUL byte at byte 15");
}

// OpenCV 4.6's YAML parser never returned from these files (found by
// fuzzing; tests/fuzz/corpus/calibration/second_yaml_directive.yaml and
// neighbours), so tsp-ingest --calib hung on them. YAML is read by yaml-cpp
// now: each is a clear error, and returns (ctest's timeout would fail it).
TEST(Calibration, FilesThatHungOpenCVsYamlParserAreClearErrors) {
  TempDir dir;
  const fs::path path = dir.path / "c.yaml";
  const std::string not_a_map =
      ": not a calibration: expected a map of camera_matrix, distortion_coefficients, "
      "image_width and image_height";
  EXPECT_EQ(calibration_error(path, "%YAML:1.0\n---%YAML:1.0\n--\n-\nimage_wimage_"),
            path.string() + not_a_map);
  EXPECT_EQ(calibration_error(path, "%YAML:1.0\n---%YA;L:1.0\n--\n-\n"), path.string() + not_a_map);
  EXPECT_EQ(calibration_error(path, "%YAML:1.0\n---)YAML:1.0\n"), path.string() + not_a_map);
  // A marker as OpenCV writes it (and with CRLF) still reads.
  EXPECT_EQ(calibration_error(path, tsp::vision::calibration_yaml(camera())), "");
  EXPECT_EQ(calibration_error(path, "%YAML:1.0\r\n--- \r\nimage_width: 640\r\n"),
            path.string() + ": calibration field camera_matrix: missing");
}

// Found by fuzzing (tests/fuzz/corpus/calibration/garbled_xml_declaration.xml):
// OpenCV's XML parser dereferenced a null pointer on this 37-byte garbled
// declaration. XML is read by tinyxml2 now, which says where it stopped.
TEST(Calibration, AGarbledXmlDeclarationIsAClearError) {
  TempDir dir;
  const fs::path path = dir.path / "c.xml";
  const std::string text = "<?xml von=   " + std::string(14, '\r') + "\"#.\xe2\"?><ope";
  EXPECT_EQ(calibration_error(path, text),
            path.string() + ":1: not a calibration (YAML, JSON or XML): XML error parsing element");
}

// OpenCV's XML as its calibration sample writes it, read value by value;
// errors name the element's line.
TEST(Calibration, ReadsOpenCvXmlAndNamesTheLineOfABadValue) {
  TempDir dir;
  const fs::path path = dir.path / "c.xml";
  const auto xml = [](const std::string& k_data, const std::string& width) {
    return "<?xml version=\"1.0\"?>\n<opencv_storage>\n<image_width>" + width +
           "</image_width>\n<image_height>480</image_height>\n"
           "<camera_matrix type_id=\"opencv-matrix\">\n  <rows>3</rows>\n  <cols>3</cols>\n"
           "  <dt>d</dt>\n  <data>\n    " +
           k_data +
           "</data></camera_matrix>\n<distortion_coefficients type_id=\"opencv-matrix\">\n"
           "  <rows>5</rows>\n  <cols>1</cols>\n  <dt>d</dt>\n  <data>\n"
           "    -0.25 0.125 1e-3 -2e-3 0.</data></distortion_coefficients>\n</opencv_storage>\n";
  };
  spit(path, xml("6.0e+02 0. 319.5 0. 601. 239.5\n    0. 0. 1.", "640"));
  const CameraModel cam = tsp::vision::read_calibration(path);
  EXPECT_EQ(cam.K(0, 0), 600.0);
  EXPECT_EQ(cam.K(1, 1), 601.0);
  EXPECT_EQ(cam.K(0, 2), 319.5);
  EXPECT_EQ(cam.K(1, 2), 239.5);
  EXPECT_EQ(cam.distortion, (std::vector<double>{-0.25, 0.125, 1e-3, -2e-3, 0.0}));
  EXPECT_EQ(cam.size, cv::Size(640, 480));
  // <data> starts on line 9.
  EXPECT_EQ(calibration_error(path, xml("600 0 319.5 0 600 abc 0 0 1", "640")),
            path.string() + ":9: calibration field camera_matrix: expected a number, got 'abc'");
  EXPECT_EQ(calibration_error(path, xml("600 0 319.5 0 600 239.5 0 0 1 7", "640")),
            path.string() +
                ":9: calibration field camera_matrix: expected rows x cols = 9 numbers in data");
  EXPECT_EQ(
      calibration_error(path, xml("600 0 319.5 0 600 239.5 0 0 1", " 64O ")),
      path.string() + ":3: calibration field image_width: expected a positive integer, got '64O'");
  EXPECT_EQ(calibration_error(path, "<?xml version=\"1.0\"?>\n<storage/>\n"),
            path.string() +
                ":2: not a calibration: expected <opencv_storage> holding camera_matrix, "
                "distortion_coefficients, image_width and image_height");
}

// ROS's camera_calibration writes camera_info YAML: the same fields, no
// tags, and its own extras (camera_name, distortion_model, rectification
// and projection matrices), which are ignored.
TEST(Calibration, ReadsRosCameraInfoYaml) {
  TempDir dir;
  const fs::path path = dir.path / "ost.yaml";
  spit(path,
       "image_width: 752\nimage_height: 480\ncamera_name: narrow_stereo\n"
       "camera_matrix:\n  rows: 3\n  cols: 3\n"
       "  data: [458.654, 0, 367.215, 0, 457.296, 248.375, 0, 0, 1]\n"
       "distortion_model: plumb_bob\n"
       "distortion_coefficients:\n  rows: 1\n  cols: 5\n"
       "  data: [-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05, 0.0]\n"
       "rectification_matrix:\n  rows: 3\n  cols: 3\n  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]\n");
  const CameraModel cam = tsp::vision::read_calibration(path);
  EXPECT_EQ(cam.size, cv::Size(752, 480));
  EXPECT_EQ(cam.K(0, 0), 458.654);
  EXPECT_EQ(cam.K(1, 1), 457.296);
  EXPECT_EQ(cam.K(0, 2), 367.215);
  EXPECT_EQ(cam.K(1, 2), 248.375);
  EXPECT_EQ(cam.K(2, 2), 1.0);
  EXPECT_EQ(cam.distortion,
            (std::vector<double>{-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05, 0.0}));
}

// Errors name the line and column of the value at fault.
TEST(Calibration, AnErrorNamesTheLineAndColumnOfTheValue) {
  TempDir dir;
  const fs::path path = dir.path / "c.yaml";
  const std::string head =
      "image_width: 640\nimage_height: 480\ncamera_matrix:\n  rows: 3\n  cols: 3\n";
  const std::string dist = "distortion_coefficients: {rows: 1, cols: 4, data: [0, 0, 0, 0]}\n";
  //                         line 6: "  data: [600, 0, x, ..." puts x at column 18.
  EXPECT_EQ(calibration_error(path, head + "  data: [600, 0, x, 0, 600, 240, 0, 0, 1]\n" + dist),
            path.string() + ":6:18: calibration field camera_matrix: expected a number, got 'x'");
  EXPECT_EQ(calibration_error(path, head + "  data: [600, 0, 320, 0, 600, 240, 0, 0]\n" + dist),
            path.string() +
                ":6:9: calibration field camera_matrix: expected rows x cols = 9 numbers in data");
  const std::string k =
      "camera_matrix: {rows: 3, cols: 3, data: [600, 0, 320, 0, 600, 240, 0, 0, 1]}\n";
  EXPECT_EQ(calibration_error(path, k + dist + "image_width: 640.5\n"),
            path.string() +
                ":3:14: calibration field image_width: expected a positive integer, got "
                "'640.5'");
  // A file of megabytes is not a calibration, and is not parsed.
  EXPECT_EQ(calibration_error(path, head + std::string(1 << 20, '#')),
            path.string() + ": a calibration of " + std::to_string(head.size() + (1 << 20)) +
                " bytes; expected a YAML, JSON or XML file under 1 MiB");
}
