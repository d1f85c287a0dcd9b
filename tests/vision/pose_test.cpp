// The moving camera: the pose log read, interpolated to frame times
// (position linear, attitude slerp), composed with the mount, and the same
// projection as the fixed camera placing the target from it.

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "vision/camera.hpp"
#include "vision/pose_log.hpp"

using tsp::vision::BodyPose;
using tsp::vision::CameraModel;
using tsp::vision::CameraMount;
using tsp::vision::PoseLog;

namespace {

constexpr double kDeg = M_PI / 180.0;

// Rotations about the world axes written out, not through the library.
Eigen::Matrix3d rot_x(double a) {
  Eigen::Matrix3d R;
  R << 1, 0, 0, 0, std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a);
  return R;
}
Eigen::Matrix3d rot_y(double a) {
  Eigen::Matrix3d R;
  R << std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a);
  return R;
}
Eigen::Matrix3d rot_z(double a) {
  Eigen::Matrix3d R;
  R << std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1;
  return R;
}
// Body forward-left-up to world for yaw (ccw from east), pitch (nose up),
// roll (right side down), degrees.
Eigen::Matrix3d attitude(double yaw, double pitch, double roll) {
  return rot_z(yaw * kDeg) * rot_y(-pitch * kDeg) * rot_x(roll * kDeg);
}

CameraModel camera() {
  CameraModel cam;
  cam.K = cv::Matx33d(600, 0, 319.5, 0, 600, 239.5, 0, 0, 1);
  cam.distortion = {-0.05, 0.01, 0.001, -0.0005, 0.002};
  cam.size = {640, 480};
  return cam;
}

// Pinhole with OpenCV's radial-tangential distortion (k1,k2,p1,p2,k3),
// written out for the test.
Eigen::Vector2d pixel(const CameraModel& cam, const Eigen::Matrix3d& R_w_c,
                      const Eigen::Vector3d& c_w, const Eigen::Vector3d& p_w) {
  const Eigen::Vector3d p = R_w_c.transpose() * (p_w - c_w);
  const double x = p.x() / p.z(), y = p.y() / p.z();
  const double k1 = cam.distortion[0], k2 = cam.distortion[1], p1 = cam.distortion[2],
               p2 = cam.distortion[3], k3 = cam.distortion[4];
  const double r2 = x * x + y * y;
  const double radial = 1 + k1 * r2 + k2 * r2 * r2 + k3 * r2 * r2 * r2;
  const double xd = x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x);
  const double yd = y * radial + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y;
  return {cam.K(0, 0) * xd + cam.K(0, 2), cam.K(1, 1) * yd + cam.K(1, 2)};
}

// Camera x right, y down, z forward in a forward-left-up frame.
Eigen::Matrix3d cv_in_flu() {
  Eigen::Matrix3d R;
  R.col(0) = -Eigen::Vector3d::UnitY();  // right = -left
  R.col(1) = -Eigen::Vector3d::UnitZ();  // down = -up
  R.col(2) = Eigen::Vector3d::UnitX();   // forward
  return R;
}

std::string error_of(const std::string& text) {
  try {
    tsp::vision::parse_pose_log(text, "own.csv");
  } catch (const tsp::InputError& e) {
    return e.what();
  }
  return "no error";
}

// A flight: position linear in time, yaw at a constant rate, pitch and roll
// fixed. Slerp between two such attitudes is exactly the attitude between
// them (the relative turn is about one axis), so the interpolated pose is
// the true one at any time and the recovery can be held to 1e-6 m.
struct Flight {
  Eigen::Vector3d p0{0, -80, 2}, v{0.4, 6.0, 0.4};  // [m], [m/s]
  double yaw0 = 86.0, yaw_rate = 0.2, pitch = 8.0, roll = -3.0;
  Eigen::Vector3d position(double t) const { return p0 + t * v; }
  Eigen::Matrix3d R_w_b(double t) const { return attitude(yaw0 + yaw_rate * t, pitch, roll); }

  // One row per second over 0..10 s, the attitude in either form.
  std::string log(bool quaternion) const {
    std::ostringstream os;
    os.precision(17);
    os << "# own UAV\n"
       << (quaternion ? "t,pe,pn,pu,qw,qx,qy,qz,speed\n" : "t,x,y,z,roll,pitch,yaw\n");
    for (int k = 0; k <= 10; ++k) {
      const double t = k;
      const Eigen::Vector3d p = position(t);
      os << t << ',' << p.x() << ',' << p.y() << ',' << p.z() << ',';
      if (quaternion) {
        // Half-angle products by hand: q = qz(yaw) qy(-pitch) qx(roll).
        const double y = (yaw0 + yaw_rate * t) * kDeg / 2, pi = -pitch * kDeg / 2,
                     r = roll * kDeg / 2;
        const Eigen::Quaterniond q = Eigen::Quaterniond(std::cos(y), 0, 0, std::sin(y)) *
                                     Eigen::Quaterniond(std::cos(pi), 0, std::sin(pi), 0) *
                                     Eigen::Quaterniond(std::cos(r), std::sin(r), 0, 0);
        const double s = (k % 2) ? -1.0 : 1.0;  // q and -q alike: slerp must take the short way
        os << s * q.w() << ',' << s * q.x() << ',' << s * q.y() << ',' << s * q.z() << ",12.5\n";
      } else {
        os << roll << ',' << pitch << ',' << yaw0 + yaw_rate * t << '\n';
      }
    }
    return os.str();
  }
};

}  // namespace

TEST(PoseLog, InterpolatesPositionLinearlyAndAttitudeBySlerp) {
  const PoseLog log = tsp::vision::parse_pose_log(
      "t,pe,pn,pu,roll,pitch,yaw\n"
      "10,0,0,0,0,0,0\n"
      "12,4,-2,6,0,0,90\n"
      "13,4,-2,6,60,0,90\n",
      "own.csv");
  ASSERT_EQ(log.rows.size(), 3u);
  EXPECT_EQ(log.t_first(), 10.0);
  EXPECT_EQ(log.t_last(), 13.0);

  // A quarter of the way from yaw 0 to 90: yaw 22.5, position a quarter along.
  const auto a = tsp::vision::interpolate(log, 10.5);
  ASSERT_TRUE(a);
  EXPECT_TRUE(a->position.isApprox(Eigen::Vector3d(1, -0.5, 1.5), 1e-15));
  const Eigen::Quaterniond yaw_22_5(std::cos(11.25 * kDeg), 0, 0, std::sin(11.25 * kDeg));
  EXPECT_NEAR(a->attitude.angularDistance(yaw_22_5), 0.0, 1e-12);

  // Then a roll of 60 degrees about the (now north-pointing) forward axis:
  // at 12.25 s a quarter of it, 15 degrees: body left tilts up by sin 15.
  const auto b = tsp::vision::interpolate(log, 12.25);
  ASSERT_TRUE(b);
  EXPECT_TRUE(b->position.isApprox(Eigen::Vector3d(4, -2, 6), 1e-15));
  const Eigen::Vector3d left = b->attitude * Eigen::Vector3d::UnitY();
  EXPECT_TRUE(left.isApprox(Eigen::Vector3d(-std::cos(15 * kDeg), 0, std::sin(15 * kDeg)), 1e-12))
      << left.transpose();

  // The ends are inside, anything beyond them is not.
  EXPECT_TRUE(tsp::vision::interpolate(log, 10.0));
  EXPECT_TRUE(tsp::vision::interpolate(log, 13.0));
  EXPECT_FALSE(tsp::vision::interpolate(log, 9.99));
  EXPECT_FALSE(tsp::vision::interpolate(log, 13.01));
}

TEST(PoseLog, SlerpTakesTheShortWayWhenTheQuaternionFlipsSign) {
  // yaw 0 then yaw 90 written as -q: the same attitude; halfway is yaw 45,
  // not 225.
  const double c = std::cos(45 * kDeg), s = std::sin(45 * kDeg);
  std::ostringstream text;
  text.precision(17);
  text << "t,pe,pn,pu,qw,qx,qy,qz\n0,0,0,0,1,0,0,0\n1,0,0,0," << -c << ",0,0," << -s << "\n";
  const PoseLog log = tsp::vision::parse_pose_log(text.str(), "own.csv");
  const auto half = tsp::vision::interpolate(log, 0.5);
  ASSERT_TRUE(half);
  const Eigen::Vector3d forward = half->attitude * Eigen::Vector3d::UnitX();
  EXPECT_TRUE(forward.isApprox(Eigen::Vector3d(c, s, 0), 1e-12)) << forward.transpose();
}

TEST(PoseLog, RollPitchYawFollowTheStatedConvention) {
  // yaw ccw from east, pitch nose up, roll right side down, ZYX.
  const PoseLog log =
      tsp::vision::parse_pose_log("t,pe,pn,pu,roll,pitch,yaw\n0,0,0,0,20,30,90\n", "own.csv");
  const Eigen::Matrix3d R = log.rows[0].attitude.toRotationMatrix();
  EXPECT_TRUE(R.isApprox(attitude(90, 30, 20), 1e-12));
  // The nose: north and up by sin 30.
  EXPECT_TRUE((R * Eigen::Vector3d::UnitX())
                  .isApprox(Eigen::Vector3d(0, std::cos(30 * kDeg), std::sin(30 * kDeg)), 1e-12));
}

TEST(PoseLog, CameraPoseIsTheBodyPoseThenTheMount) {
  BodyPose body;
  body.position = {10, 20, 30};
  body.attitude = Eigen::Quaterniond(attitude(90, 0, 0));  // nose north
  // Camera turned 90 degrees left on the body and 1 m forward of it.
  const CameraMount mount{90, 0, 0, {1, 0, 0}};
  const tsp::vision::CameraPose pose = tsp::vision::camera_pose(body, mount);
  EXPECT_TRUE(pose.position.isApprox(Eigen::Vector3d(10, 21, 30), 1e-12));
  const Eigen::Matrix3d R = pose.R_w_c();
  EXPECT_TRUE(R.col(2).isApprox(Eigen::Vector3d(-1, 0, 0), 1e-12));  // looking west
  EXPECT_TRUE(R.col(1).isApprox(Eigen::Vector3d(0, 0, -1), 1e-12));  // image down = down
  // The default mount is a camera looking along body +x: the fixed camera
  // with the body's angles.
  body.attitude = Eigen::Quaterniond(attitude(70, 9.5, 2));
  const tsp::vision::CameraPose fixed{{10, 20, 30}, 70, 9.5, 2};
  EXPECT_TRUE(tsp::vision::camera_pose(body, {}).R_w_c().isApprox(fixed.R_w_c(), 1e-12));
  EXPECT_TRUE(cv_in_flu().isApprox(tsp::vision::camera_axes_in_forward_left_up()));
}

TEST(PoseLog, MovingCameraRecoversTheTargetAndBothAttitudeFormsAgree) {
  const CameraModel cam = camera();
  const Flight flight;
  const CameraMount mount{5, 3, 1, {0.3, 0.1, -0.2}};
  const Eigen::Matrix3d R_b_c = attitude(5, 3, 1) * cv_in_flu();
  const PoseLog euler = tsp::vision::parse_pose_log(flight.log(false), "euler.csv");
  const PoseLog quat = tsp::vision::parse_pose_log(flight.log(true), "quat.csv");
  const std::vector<Eigen::Vector3d> targets{{5, 0, 10}, {-3, 8, 10}, {12, 4, 10}};
  double last_trace = 1e300;
  for (double t = 0.0; t <= 10.0; t += 0.37) {
    const Eigen::Matrix3d R_w_b = flight.R_w_b(t);
    const Eigen::Vector3d c_w = flight.position(t) + R_w_b * mount.offset;
    for (std::size_t i = 0; i < targets.size(); ++i) {
      const Eigen::Vector2d uv = pixel(cam, R_w_b * R_b_c, c_w, targets[i]);
      ASSERT_TRUE(uv.x() > 0 && uv.x() < 640 && uv.y() > 0 && uv.y() < 480) << uv.transpose();
      std::vector<tsp::vision::Fix> fixes;
      for (const PoseLog* log : {&euler, &quat}) {
        const auto body = tsp::vision::interpolate(*log, t);
        ASSERT_TRUE(body);
        const auto fix = tsp::vision::place_on_plane(cam, tsp::vision::camera_pose(*body, mount),
                                                     10.0, uv, {0.5});
        ASSERT_TRUE(fix);
        EXPECT_NEAR(fix->p.x(), targets[i].x(), 1e-6) << log->name << " t " << t;
        EXPECT_NEAR(fix->p.y(), targets[i].y(), 1e-6) << log->name << " t " << t;
        EXPECT_NEAR(fix->range, (targets[i] - c_w).norm(), 1e-6);
        fixes.push_back(*fix);
      }
      EXPECT_TRUE(fixes[0].p.head<2>().isApprox(fixes[1].p.head<2>(), 1e-12));
      EXPECT_TRUE(fixes[0].R().isApprox(fixes[1].R(), 1e-6));
      // The camera closes on the first target: the same pixel noise covers
      // less ground.
      if (i == 0) {
        EXPECT_LT(fixes[0].R().trace(), last_trace) << "t " << t;
        last_trace = fixes[0].R().trace();
      }
    }
  }
}

TEST(PoseLog, BadLogsNameFileLineAndColumn) {
  const std::string q = "t,pe,pn,pu,qw,qx,qy,qz\n";
  EXPECT_EQ(error_of("t,pe,pn,qw,qx,qy,qz\n0,0,0,1,0,0,0\n"),
            "own.csv:1: missing column pu or z in the header");
  EXPECT_EQ(error_of("t,pe,pn,pu,qw,qx,qy\n0,0,0,0,1,0,0\n"),
            "own.csv:1: missing column qz in the header");
  EXPECT_EQ(error_of("t,pe,pn,pu\n0,0,0,0\n"),
            "own.csv:1: missing attitude: columns qw,qx,qy,qz or roll,pitch,yaw [deg]");
  EXPECT_EQ(error_of("t,pe,pn,pu,qw,qx,qy,qz,yaw\n0,0,0,0,1,0,0,0,0\n"),
            "own.csv:1: attitude given twice: either qw,qx,qy,qz or roll,pitch,yaw");
  EXPECT_EQ(error_of("t,pe,x,pn,pu,roll,pitch,yaw\n"), "own.csv:1:3: column pe or x given twice");
  EXPECT_EQ(error_of(q + "0,0,0,0,1,0,0,0\n1,0, 2.5e,0,1,0,0,0\n"),
            "own.csv:3:3: expected a number for pn, got '2.5e'");
  EXPECT_EQ(error_of(q + "0,0,0,0,1,0,0,0\n1,0,nan,0,1,0,0,0\n"),
            "own.csv:3:3: expected a number for pn, got 'nan'");
  EXPECT_EQ(error_of(q + "0,0,0,0,1,0,0,0\n0,0,0,0,1,0,0,0\n"),
            "own.csv:3:1: time does not increase");
  EXPECT_EQ(error_of(q + "2,0,0,0,1,0,0,0\n1,0,0,0,1,0,0,0\n"),
            "own.csv:3:1: time does not increase");
  EXPECT_EQ(error_of(q + "0,0,0,0,1,0,0\n"),
            "own.csv:2: expected 8 fields as in the header, got 7");
  EXPECT_EQ(error_of(q + "0,0,0,0,0.5,0,0,0\n"),
            "own.csv:2:5: quaternion qw,qx,qy,qz has norm 0.500000, expected 1");
  EXPECT_EQ(error_of("# nothing\n"), "own.csv: empty: expected a header and rows");
  EXPECT_EQ(error_of(q), "own.csv:1: a header but no rows");
  EXPECT_THROW(tsp::vision::read_pose_log("/nonexistent/own.csv"), tsp::InputError);
}
