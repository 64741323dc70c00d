// Camera model: rotation convention, projection and its inverse, frustum, bad input.
#include <gtest/gtest.h>

#include <random>

#include "common/error.hpp"
#include "geometry/camera.hpp"

using namespace dronecine;
using namespace dronecine::geometry;

TEST(CameraRotation, FollowsTheConventions) {
  // yaw 0 looks +Y, positive yaw turns left, positive tilt looks up.
  EXPECT_LT((camera_rotation(0, 0, 0, 0).col(1) - Vec3(0, 1, 0)).norm(), 1e-15);
  EXPECT_LT((camera_rotation(0, 0, kPi / 2, 0).col(1) - Vec3(-1, 0, 0)).norm(), 1e-15);
  EXPECT_GT(camera_rotation(0, 0, 0.3, 0.2).col(1).z(), 0);
  // Zero roll keeps x_c horizontal whatever the yaw and tilt.
  EXPECT_NEAR(camera_rotation(0, 0.1, 1.3, -0.7).col(0).z(), 0.0, 1e-15);
  EXPECT_GT(std::abs(camera_rotation(0.2, 0, 1.3, -0.7).col(0).z()), 0.1);
}

TEST(CameraProjection, RoundTripsThroughViewRays) {
  std::mt19937_64 g(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 5000; ++i) {
    CameraModel cam;
    cam.fov_h = 0.3 + 2.5 * (u(g) + 1) / 2;
    cam.aspect = 0.5 + (u(g) + 1);
    DroneConfig q{Vec3(u(g), u(g), u(g)) * 10, u(g), u(g), u(g) * 3, u(g)};
    const Vec2 s(u(g), u(g));
    const Vec3 p = q.position + (2 + 8 * (u(g) + 1)) * view_ray(cam, camera_rotation(q), s).normalized();
    const ScreenPoint sp = project(cam, q, p);
    ASSERT_TRUE(sp.in_front);
    EXPECT_LT((sp.xy - s).norm(), 1e-9);
    EXPECT_TRUE(make_frustum(cam, q).contains(p, -1e-9) == (std::abs(s.x()) <= 1 && std::abs(s.y()) <= 1));
  }
}

TEST(CameraProjection, ScreenEdgesMatchTheFov) {
  CameraModel cam;
  cam.fov_h = kPi / 2;
  cam.aspect = 2;
  const DroneConfig q;
  EXPECT_NEAR(project(cam, q, Vec3(1, 1, 0)).xy.x(), 1.0, 1e-15) << "45 degrees right is the right edge";
  EXPECT_NEAR(project(cam, q, Vec3(0, 1, 0.5)).xy.y(), 1.0, 1e-15) << "tan(fov_v/2) = tan(fov_h/2)/aspect";
  const ScreenPoint behind = project(cam, q, Vec3(0.2, -3, 0));
  EXPECT_FALSE(behind.in_front);
  EXPECT_TRUE(std::isfinite(behind.xy.x()) && std::isfinite(behind.xy.y()));
  EXPECT_TRUE(std::isfinite(project(cam, q, Vec3(0, 0, 0)).xy.x())) << "the eye itself never gives NaN";
  EXPECT_NEAR(fov_v(cam), 2 * std::atan(0.5), 1e-15);
}

TEST(CameraFrustum, NearFarAndCorners) {
  CameraModel cam;
  cam.near_clip = 0.5;
  cam.far_clip = 20;
  const DroneConfig q{Vec3(1, 2, 3), 0, 0, 0.4, -0.2};
  const Frustum f = make_frustum(cam, q);
  const Vec3 fwd = camera_rotation(q).col(1);
  EXPECT_FALSE(f.contains(q.position + 0.4 * fwd));
  EXPECT_TRUE(f.contains(q.position + 0.6 * fwd));
  EXPECT_TRUE(f.contains(q.position + 19.9 * fwd));
  EXPECT_FALSE(f.contains(q.position + 20.1 * fwd));
  for (const Vec3& c : f.corners) EXPECT_TRUE(f.contains(c, -1e-9));
}

TEST(CameraValidation, NamesTheBadField) {
  auto status = [](const CameraModel& c) {
    try {
      validate(c);
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("camera"), std::string::npos);
      return e.status();
    }
    return Status::Ok;
  };
  CameraModel c;
  EXPECT_EQ(status(c), Status::Ok);
  c.fov_h = kPi;
  EXPECT_EQ(status(c), Status::InvalidArgument);
  c = {};
  c.aspect = NAN;
  EXPECT_EQ(status(c), Status::InvalidArgument);
  c = {};
  c.far_clip = c.near_clip;
  EXPECT_EQ(status(c), Status::InvalidArgument);
  EXPECT_THROW(validate(TiltInterval{0.5, 0.1}), Error);
  EXPECT_THROW(validate(TiltInterval{-2, 0.1}), Error);
}
