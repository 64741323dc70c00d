// Framing metrics: 0 on a matching framing, 2 on opposite ones, always in [0, 2]; visibility
// flags against a known scene.
#include <gtest/gtest.h>

#include <random>

#include "box_mesh.hpp"
#include "common/error.hpp"
#include "framing/framing_metrics.hpp"
#include "orientation/feasible_orientation.hpp"
#include "scene/scene.hpp"

using namespace dronecine;
using namespace dronecine::framing;
using geometry::CameraModel;
using geometry::DroneConfig;
using geometry::kPi;

namespace {

scene::Scene floor_and_cube() {
  const dctest::Soup s = dctest::floor_and_cube();
  scene::SceneSettings st;
  st.ceiling_z = 4;
  return scene::Scene(scene::mesh_from_arrays(s.xyz.data(), s.vertex_count(), s.indices.data(), s.triangle_count(), st.import), st);
}

// A configuration that places each target where the request says, measured back into a spec.
TargetSpec spec_of(const CameraModel& cam, const DroneConfig& q, const FramedTarget& t) {
  const FramingMetrics m = evaluate_framing(cam, q, {&t, 1}, std::vector<TargetSpec>{TargetSpec{}}, nullptr);
  return {m.targets[0].screen, m.targets[0].size, m.targets[0].view_azimuth, m.targets[0].view_elevation};
}

}  // namespace

TEST(FramingMetrics, ZeroWhenTheFramingMatches) {
  std::mt19937_64 g(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 2000; ++i) {
    CameraModel cam;
    cam.fov_h = 1.0 + 0.5 * u(g);
    const DroneConfig q{Vec3(u(g), u(g), 1 + u(g)) * 5, 0, 0, u(g) * kPi, 0.5 * u(g)};
    std::vector<FramedTarget> targets;
    std::vector<TargetSpec> specs;
    for (int k = 0; k < 3; ++k) {
      const Vec3 ray = geometry::view_ray(cam, geometry::camera_rotation(q), Vec2(u(g), u(g))).normalized();
      FramedTarget t{q.position + (2 + 4 * (u(g) + 1)) * ray, 0.2 + 0.1 * (u(g) + 1), u(g) * kPi};
      targets.push_back(t);
      specs.push_back(spec_of(cam, q, t));
    }
    const FramingMetrics m = evaluate_framing(cam, q, targets, specs, nullptr);
    EXPECT_NEAR(m.position, 0.0, 1e-9);
    EXPECT_NEAR(m.size, 0.0, 1e-9);
    EXPECT_NEAR(m.view_angle, 0.0, 1e-9);
  }
}

TEST(FramingMetrics, TwoWhenOpposite) {
  CameraModel cam;
  // Camera at the origin looking +Y at a target facing the camera (yaw pi faces -Y).
  const DroneConfig q{Vec3(0, 0, 1), 0, 0, 0, 0};
  const FramedTarget t{Vec3(0, 5, 1), 0.3, kPi};
  TargetSpec behind;
  behind.view_azimuth = kPi;  // wanted from behind, seen from the front
  behind.size = 1e9;          // wanted huge, seen small
  behind.screen = Vec2(1, 1);
  FramingMetrics m = evaluate_framing(cam, q, {&t, 1}, {&behind, 1}, nullptr);
  EXPECT_NEAR(m.view_angle, 2.0, 1e-12);
  EXPECT_NEAR(m.size, 2.0, 1e-6);
  EXPECT_NEAR(m.position, 1.0, 1e-12) << "centre to corner is half the diagonal";
  // Opposite corners score 2.
  const DroneConfig q2{Vec3(0, 0, 1), 0, 0, 0, 0};
  const geometry::Mat3 R = geometry::camera_rotation(q2);
  const FramedTarget corner{q2.position + 5 * geometry::view_ray(cam, R, Vec2(-1, -1)), 0.3, 0};
  m = evaluate_framing(cam, q2, {&corner, 1}, {&behind, 1}, nullptr);
  EXPECT_NEAR(m.position, 2.0, 1e-9);
  EXPECT_TRUE(m.targets[0].on_screen);
  // Behind the camera: position distance 2, not on screen.
  const FramedTarget back{Vec3(0, -5, 1), 0.3, 0};
  m = evaluate_framing(cam, q, {&back, 1}, {&behind, 1}, nullptr);
  EXPECT_EQ(m.position, 2.0);
  EXPECT_FALSE(m.targets[0].on_screen);
}

TEST(FramingMetrics, AlwaysWithinZeroAndTwo) {
  std::mt19937_64 g(9);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 3000; ++i) {
    CameraModel cam;
    const DroneConfig q{Vec3(u(g), u(g), u(g)) * 5, 0, 0, u(g) * kPi, u(g)};
    const FramedTarget t{Vec3(u(g), u(g), u(g)) * 5, 0.05 + (u(g) + 1), u(g) * 4};
    const TargetSpec s{Vec2(u(g), u(g)) * 1.5, 0.01 + (u(g) + 1), u(g) * 4, u(g) * kPi / 2};
    const FramingMetrics m = evaluate_framing(cam, q, {&t, 1}, {&s, 1}, nullptr);
    for (double v : {m.position, m.size, m.view_angle}) {
      EXPECT_GE(v, 0.0);
      EXPECT_LE(v, 2.0);
    }
  }
}

TEST(FramingMetrics, OcclusionByTheScene) {
  const scene::Scene sc = floor_and_cube();
  CameraModel cam;
  const FramedTarget t{Vec3(5, 8, 0.5), 0.3, 0};
  const TargetSpec s;
  // Looking along +Y through the cube at (5, 5, 0.5).
  DroneConfig q{Vec3(5, 2, 0.5), 0, 0, 0, 0};
  FramingMetrics m = evaluate_framing(cam, q, {&t, 1}, {&s, 1}, &sc);
  EXPECT_TRUE(m.targets[0].occlusion_tested);
  EXPECT_TRUE(m.targets[0].on_screen);
  EXPECT_FALSE(m.targets[0].unoccluded);
  q.position = Vec3(5, 2, 2.5);  // above the cube
  m = evaluate_framing(cam, q, {&t, 1}, {&s, 1}, &sc);
  EXPECT_TRUE(m.targets[0].unoccluded);
  m = evaluate_framing(cam, q, {&t, 1}, {&s, 1}, nullptr);
  EXPECT_FALSE(m.targets[0].occlusion_tested);
}

TEST(FramingMetrics, BadInput) {
  CameraModel cam;
  const DroneConfig q;
  const FramedTarget t{Vec3(0, 5, 0), 0.3, 0};
  TargetSpec s;
  EXPECT_THROW(evaluate_framing(cam, q, {}, {}, nullptr), Error);
  s.size = 0;
  EXPECT_THROW(evaluate_framing(cam, q, {&t, 1}, {&s, 1}, nullptr), Error);
  s = {};
  FramedTarget bad = t;
  bad.radius = -1;
  EXPECT_THROW(evaluate_framing(cam, q, {&bad, 1}, {&s, 1}, nullptr), Error);
  DroneConfig nq;
  nq.yaw = NAN;
  EXPECT_THROW(evaluate_framing(cam, nq, {&t, 1}, {&s, 1}, nullptr), Error);
}
