// Tests of lib/simulate's camera flight against the motions written out
// here: a point moving east, a circle through its start.

#include "simulate/camera_flight.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/error.hpp"

namespace {

using tsp::sim::camera_at;
using tsp::sim::CameraFlight;
using tsp::sim::CameraMotion;
using tsp::sim::CameraState;

constexpr double kPi = 3.14159265358979323846;

CameraFlight flight(CameraMotion motion) {
  CameraFlight f;
  f.motion = motion;
  f.start = {3.0, -40.0, 2.0};
  f.yaw_deg = 80.0;
  f.pitch_deg = 5.0;
  f.roll_deg = 1.0;
  f.speed = 2.5;
  f.radius = 4.0;
  return f;
}

TEST(CameraFlight, StillStaysAtTheStartPose) {
  const CameraState c = camera_at(flight(CameraMotion::Still), 7.0);
  EXPECT_EQ(c.t, 7.0);
  EXPECT_EQ(c.position, Eigen::Vector3d(3.0, -40.0, 2.0));
  EXPECT_EQ(c.yaw_deg, 80.0);
  EXPECT_EQ(c.pitch_deg, 5.0);
  EXPECT_EQ(c.roll_deg, 1.0);
}

TEST(CameraFlight, LineFliesEastAtItsSpeedWithTheAttitudeFixed) {
  const CameraState c = camera_at(flight(CameraMotion::Line), 4.0);
  EXPECT_NEAR((c.position - Eigen::Vector3d(3.0 + 10.0, -40.0, 2.0)).norm(), 0.0, 1e-12);
  EXPECT_EQ(c.yaw_deg, 80.0);
  EXPECT_EQ(c.roll_deg, 1.0);
}

TEST(CameraFlight, OrbitCirclesThroughItsStartAtItsSpeed) {
  const CameraFlight f = flight(CameraMotion::Orbit);
  const double lap = 2 * kPi * f.radius / f.speed;  // [s]
  // The centre is one radius west of the start; every point is on the circle.
  const Eigen::Vector3d centre = f.start - Eigen::Vector3d(f.radius, 0, 0);
  for (int k = 0; k <= 16; ++k) {
    const CameraState c = camera_at(f, lap * k / 16.0);
    EXPECT_NEAR((c.position - centre).norm(), f.radius, 1e-9) << k;
    EXPECT_NEAR(c.position.z(), f.start.z(), 1e-12) << k;
  }
  // A quarter lap: north of the centre, counter-clockwise.
  const CameraState q = camera_at(f, lap / 4);
  EXPECT_NEAR((q.position - (centre + Eigen::Vector3d(0, f.radius, 0))).norm(), 0.0, 1e-9);
  // Yaw sways by 8 deg with the angle flown, roll by 4 deg at twice it.
  EXPECT_NEAR(q.yaw_deg, 80.0 + 8.0, 1e-9);
  EXPECT_NEAR(camera_at(f, lap / 8).roll_deg, 1.0 + 4.0, 1e-9);
  EXPECT_EQ(q.pitch_deg, 5.0);
  const CameraState full = camera_at(f, lap);
  EXPECT_NEAR((full.position - f.start).norm(), 0.0, 1e-9);
  EXPECT_NEAR(full.yaw_deg, 80.0, 1e-9);
}

TEST(CameraFlight, ProblemNamesTheOptionAndAStillCameraHasNone) {
  CameraFlight f = flight(CameraMotion::Line);
  EXPECT_EQ(f.problem(), "");
  f.speed = -1.0;
  EXPECT_EQ(f.problem(), "camera-speed: must be 0 or positive");
  f.speed = INFINITY;
  EXPECT_EQ(f.problem(), "camera-speed: must be 0 or positive");
  f.speed = 0.0;
  f.radius = 0.0;
  EXPECT_EQ(f.problem(), "camera-radius: must be positive");
  f.motion = CameraMotion::Still;
  EXPECT_EQ(f.problem(), "");
}

TEST(CameraFlight, PanStaysAtItsStartAndSweepsTwelveDegreesInYawEveryTwentySeconds) {
  const CameraFlight f = flight(CameraMotion::Pan);
  EXPECT_EQ(f.problem(), "");
  for (double t : {0.0, 5.0, 10.0, 15.0, 20.0, 2.5}) {
    const CameraState c = camera_at(f, t);
    EXPECT_EQ(c.position, f.start) << t;
    EXPECT_EQ(c.pitch_deg, 5.0) << t;
    EXPECT_EQ(c.roll_deg, 1.0) << t;
  }
  EXPECT_NEAR(camera_at(f, 0.0).yaw_deg, 80.0, 1e-12);
  EXPECT_NEAR(camera_at(f, 5.0).yaw_deg, 92.0, 1e-12);   // a quarter: 12 deg left
  EXPECT_NEAR(camera_at(f, 10.0).yaw_deg, 80.0, 1e-12);  // back through the start
  EXPECT_NEAR(camera_at(f, 15.0).yaw_deg, 68.0, 1e-12);  // 12 deg right
  EXPECT_NEAR(camera_at(f, 2.5).yaw_deg, 80.0 + 12.0 * std::sqrt(0.5), 1e-12);
}

TEST(CameraFlight, MotionNamesRoundTrip) {
  for (CameraMotion m :
       {CameraMotion::Still, CameraMotion::Line, CameraMotion::Orbit, CameraMotion::Pan})
    EXPECT_EQ(tsp::sim::parse_camera_motion(tsp::sim::camera_motion_name(m)), m);
  EXPECT_THROW(tsp::sim::parse_camera_motion("hover"), tsp::ConfigError);
}

}  // namespace
