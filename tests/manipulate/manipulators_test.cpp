// Manipulators: the features that were not manipulated stay put, manipulations are
// reversible, and every output is a valid drone configuration.
#include <gtest/gtest.h>

#include "fixture.hpp"
#include "manipulate/aim.hpp"
#include "toric/toric_surface.hpp"

using namespace mtest;
using namespace dronecine::manipulate;

namespace {

constexpr double kReturnTol = 0.01;  // metres: the reversibility tolerance

// Random start poses around the actors: on a DTS, outside the floor/ceiling, looking at the
// midpoint (zero roll).
geometry::DroneConfig random_start(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  const toric::TwoTargets t{kA, kB, 1.0};
  for (;;) {
    toric::DtsCoord c{0.3 + 0.5 * u(rng), -0.1 + 0.5 * u(rng), (u(rng) < 0.5 ? -1 : 1) * (0.05 + 0.9 * u(rng))};
    const Vec3 p = toric::dts_to_world(t, c);
    if (p.z() > 0.6 && p.z() < 4.4 && p.x() > 1 && p.x() < 19 && p.y() > 1 && p.y() < 19)
      return looking_at(p, 0.5 * (kA + kB));
  }
}

double angle_at(const Vec3& p) { return std::acos(std::clamp((kA - p).normalized().dot((kB - p).normalized()), -1.0, 1.0)); }

class Seeded : public ::testing::TestWithParam<int> {};

}  // namespace

TEST_P(Seeded, DollyKeepsTargetScreenPositionAndViewAngle) {
  std::mt19937 rng(GetParam());
  std::uniform_real_distribution<double> u(0.5, 2.0);
  for (int i = 0; i < 30; ++i) {
    const auto q0 = random_start(rng);
    auto r = request(Kind::Dolly, q0, Vec2(u(rng), 0));
    r.selected = i % 2;
    const auto out = desired_pose(r).pose;
    const Vec3 T = r.targets[r.selected];
    EXPECT_NEAR((screen(r, out, r.selected) - screen(r, q0, r.selected)).norm(), 0, 1e-9);
    EXPECT_NEAR((out.position - T).norm(), (q0.position - T).norm() / r.value.x(), 1e-9) << "size scales by the ratio";
    EXPECT_NEAR((out.position - T).normalized().dot((q0.position - T).normalized()), 1, 1e-12) << "view angle kept";
  }
}

TEST_P(Seeded, ViewAngleKeepsAlphaAndMovesByTheDelta) {
  std::mt19937 rng(GetParam());
  std::uniform_real_distribution<double> u(-0.15, 0.15);
  const toric::TwoTargets t{kA, kB, 1.0};
  for (int i = 0; i < 30; ++i) {
    const auto q0 = random_start(rng);
    const auto r = request(Kind::ViewAngle, q0, Vec2(u(rng), u(rng)));
    const auto out = desired_pose(r);
    const auto c0 = toric::world_to_dts(t, q0.position), c1 = toric::world_to_dts(t, out.pose.position);
    const toric::TwoTargetSurface surf(t, c0.alpha);
    if (toric::safety_types(t, c0.alpha).first != toric::SafetyType::Concave && surf.on_toric_part(c0.theta) &&
        surf.on_toric_part(c1.theta)) {
      EXPECT_NEAR(angle_at(out.pose.position), angle_at(q0.position), 1e-6) << "the targets' angle (sizes, spacing) is kept";
    }
    EXPECT_NEAR(std::remainder(c1.theta - c0.theta - r.value.y(), 2.0), 0, 1e-6);
    EXPECT_NEAR(c1.phi - c0.phi, r.value.x(), 1e-6);
    // Framing: zero roll forces a compromise; Algorithm 1 does better than keeping the start's
    // yaw and tilt, and the mean error stays within 0.6 of the half-screen for |delta| <= 0.15.
    auto kept = out.pose;
    kept.yaw = q0.yaw, kept.tilt = q0.tilt;
    double err = 0, err_kept = 0;
    for (int k = 0; k < 2; ++k) {
      err += 0.5 * (screen(r, out.pose, k) - screen(r, q0, k)).norm();
      err_kept += 0.5 * (screen(r, kept, k) - screen(r, q0, k)).norm();
    }
    EXPECT_LE(err, err_kept + 1e-9);
    EXPECT_LT(err, 0.6);
  }
}

TEST_P(Seeded, PositionManipulatorPlacesSelectedTargetAndKeepsTheOther) {
  std::mt19937 rng(GetParam());
  std::uniform_real_distribution<double> u(-0.08, 0.08);
  int exact = 0;
  for (int i = 0; i < 30; ++i) {
    const auto q0 = random_start(rng);
    auto r = request(Kind::Position, q0);
    r.selected = i % 2;
    r.value = screen(r, q0, r.selected) + Vec2(u(rng), u(rng));
    const auto out = desired_pose(r);
    EXPECT_NEAR((screen(r, out.pose, r.selected) - r.value).norm(), 0, 1e-6) << "the dragged target is where it was dropped";
    const int other = 1 - r.selected;
    const double other_err = (screen(r, out.pose, other) - screen(r, q0, other)).norm();
    exact += out.exact;
    if (out.exact) {
      EXPECT_LT(other_err, 1e-3) << "exact means the other target's framing is kept";
    }
    EXPECT_LT(other_err, 0.15) << "drags of <= 0.11 move the other target by less than 0.15";
    // The new viewpoint stays in the start's control space.
    const double th = std::abs(toric::world_to_dts(toric::TwoTargets{kA, kB, 1.0}, out.pose.position).theta);
    const Vec2 iv = control_interval(out.space);
    EXPECT_GE(th, iv.x() - 1e-6);
    EXPECT_LE(th, iv.y() + 1e-6);
  }
  EXPECT_GE(exact, 20) << "most small drags have an exact zero-roll solution";
}

TEST_P(Seeded, ManipulatingBackToTheStartReturnsThere) {
  std::mt19937 rng(GetParam());
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  for (int i = 0; i < 20; ++i) {
    const auto q0 = random_start(rng);
    // A drag: several intermediate compositions, then back to the start's.
    for (Kind k : {Kind::Position, Kind::ViewAngle}) {
      auto r = request(k, q0);
      r.selected = i % 2;
      const Vec2 home = k == Kind::Position ? screen(r, q0, r.selected) : Vec2::Zero();
      for (int s = 0; s < 4; ++s) {
        r.value = home + Vec2(u(rng), u(rng));
        r.previous = desired_pose(r).pose;
      }
      r.value = home;
      const auto back = desired_pose(r).pose;
      EXPECT_LT((back.position - q0.position).norm(), kReturnTol) << kind_name(k);
      EXPECT_NEAR(wrap_angle(back.yaw - q0.yaw), 0, 1e-3) << kind_name(k);
    }
  }
}

TEST_P(Seeded, ChainedSequencesFollowedByInversesReturn) {
  std::mt19937 rng(GetParam());
  std::uniform_real_distribution<double> u(-1, 1);
  // View-angle steps re-solve the orientation from the framing they start from, so mixed with
  // heading-relative moves their inverse would use a slightly different heading; they are
  // chained on their own below (ChainedViewAngleStepsFollowedByInversesReturn).
  const std::vector<Kind> kinds{Kind::Forward, Kind::Left, Kind::Up, Kind::Pan, Kind::Tilt, Kind::Dolly};
  for (int trial = 0; trial < 10; ++trial) {
    const auto q0 = random_start(rng);
    std::vector<std::pair<Kind, Vec2>> steps;
    auto q = q0;
    for (int s = 0; s < 8; ++s) {
      const Kind k = kinds[rng() % kinds.size()];
      Vec2 v(0.3 * u(rng), 0.1 * u(rng));
      if (k == Kind::Dolly) v = Vec2(1 + 0.2 * u(rng), 0);
      if (k == Kind::Tilt) v.x() = 0.05 * u(rng);
      if (k == Kind::ViewAngle) v = Vec2(0.05 * u(rng), 0.05 * u(rng));
      auto r = request(k, q, v);
      q = desired_pose(r).pose;
      steps.emplace_back(k, v);
    }
    for (auto it = steps.rbegin(); it != steps.rend(); ++it) {
      Vec2 inv = -it->second;
      if (it->first == Kind::Dolly) inv = Vec2(1 / it->second.x(), 0);
      q = desired_pose(request(it->first, q, inv)).pose;
    }
    std::string seq;
    for (const auto& st : steps) seq += std::string(kind_name(st.first)) + " ";
    EXPECT_LT((q.position - q0.position).norm(), kReturnTol) << "trial " << trial << ": " << seq;
    EXPECT_NEAR(wrap_angle(q.yaw - q0.yaw), 0, 1e-9);
  }
}

// Each step is its own interaction started from the last output, so each re-derives its view
// surface from its start: this holds because that surface is a function of the position
// (ViewSurfacesAreNestedAndFoundAgain).
TEST_P(Seeded, ChainedViewAngleStepsFollowedByInversesReturn) {
  std::mt19937 rng(GetParam());
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 10; ++trial) {
    const auto q0 = random_start(rng);
    std::vector<Vec2> steps;
    auto q = q0;
    for (int s = 0; s < 8; ++s) {
      steps.emplace_back(0.05 * u(rng), 0.05 * u(rng));
      q = desired_pose(request(Kind::ViewAngle, q, steps.back())).pose;
    }
    for (auto it = steps.rbegin(); it != steps.rend(); ++it) q = desired_pose(request(Kind::ViewAngle, q, -*it)).pose;
    EXPECT_LT((q.position - q0.position).norm(), kReturnTol) << "trial " << trial;
  }
}

// The view-angle surface through a point passes through it, and every point of it (in
// particular each point a view-angle step lands on) gets the same surface back: closest-convex
// leaves and the plain convex surfaces form one nested family.
TEST_P(Seeded, ViewSurfacesAreNestedAndFoundAgain) {
  std::mt19937 rng(GetParam());
  std::uniform_real_distribution<double> u(0, 1);
  for (double ds : {0.5, 1.0, 2.5}) {
    const toric::TwoTargets t{kA, kB, ds};
    const double hi = toric::max_alpha(t);
    int leaves = 0, caps = 0;
    for (int i = 0; i < 400; ++i) {
      // Mostly concave alphas (leaves), some convex ones; any angles, including near the axis.
      const double alpha = i % 4 == 0 ? toric::plane_alpha(4, ds) + (hi - toric::plane_alpha(4, ds)) * u(rng)
                                      : 0.05 + (toric::plane_alpha(4, ds) - 0.05) * u(rng);
      const toric::DtsCoord c{alpha, 2 * u(rng) - 1, (2 * u(rng) - 1) * (i % 8 == 1 ? 1.0 : 0.999)};
      const Vec3 p = toric::dts_to_world(t, c);
      const ViewSurface v = view_angle_surface(t, p);
      const toric::DtsCoord pc = toric::world_to_dts(t, p);
      const toric::TwoTargetSurface s(v.targets, v.alpha);
      EXPECT_LT((s.point(pc.phi, pc.theta) - p).norm(), 1e-9) << "ds " << ds << " i " << i;
      if (!v.leaf) continue;
      ++leaves;
      EXPECT_NE(s.safety_type(), toric::SafetyType::Convex);
      EXPECT_NEAR(v.targets.d_s, s.toric_radius() - 2.0, 1e-9) << "the closest_convex safety distance";
      EXPECT_NEAR(v.alpha, toric::world_to_dts(v.targets, p).alpha, 1e-9);
      // Other points of the same leaf find it again.
      for (int k = 0; k < 5; ++k) {
        const double th = (2 * u(rng) - 1) * 0.999;
        caps += !s.on_toric_part(th);
        const Vec3 q = s.point(2 * u(rng) - 1, th);
        const ViewSurface w = view_angle_surface(t, q);
        EXPECT_TRUE(w.leaf);
        EXPECT_NEAR(w.alpha, v.alpha, 1e-9 * std::max(1.0, 1 / v.alpha));
        EXPECT_NEAR(w.targets.d_s, v.targets.d_s, 1e-7 * std::max(1.0, v.targets.d_s));
      }
    }
    EXPECT_GT(leaves, 200);
    EXPECT_GT(caps, 50) << "the plane caps are exercised";
  }
}

TEST_P(Seeded, EveryOutputIsValidWithObstacles) {
  dctest::Soup s;
  s.box(13.5, 8, 0, 14.5, 12, 3.5);  // a wall behind B
  s.box(5, 12, 0, 7, 13, 4.5);       // a pillar beside A
  auto sc = room(s);
  scene::Shape ball;
  ball.centre = Vec3(10, 7, 2);
  ball.radius = 0.7;
  sc.obstacles().add(ball);
  std::mt19937 rng(GetParam());
  std::uniform_real_distribution<double> u(-1, 1);
  int blocked = 0, pushed = 0;
  for (int i = 0; i < 60; ++i) {
    auto q0 = random_start(rng);
    auto r0 = request(Kind::Forward, q0);
    if (!pose_is_valid(sc, r0, q0)) continue;
    const Kind k = static_cast<Kind>(rng() % 9);
    Vec2 v(u(rng), u(rng));
    if (k == Kind::Dolly) v = Vec2(0.3 + 2 * (u(rng) + 1), 0);
    if (k == Kind::Position) v = 0.6 * v;
    if (k == Kind::ViewAngle) v = 0.4 * v;
    if (k == Kind::Forward || k == Kind::Left || k == Kind::Up) v.x() *= 5;
    auto r = request(k, q0, v);
    r.selected = i % 2;
    const auto out = dronecine::manipulate::manipulate(sc, r);
    blocked += out.collision == PushPull::Blocked;
    pushed += out.collision == PushPull::Pushed;
    EXPECT_TRUE(pose_is_valid(sc, r, out.pose)) << kind_name(k) << " seed " << GetParam() << " i " << i;
    EXPECT_EQ(out.pose.roll, 0);
    EXPECT_GE(out.pose.tilt, r.drone.tilt.min);
    EXPECT_LE(out.pose.tilt, r.drone.tilt.max);
    if (out.collision == PushPull::Blocked) {
      EXPECT_EQ(out.pose.position, q0.position);
    }
  }
  RecordProperty("pushed", pushed);
  RecordProperty("blocked", blocked);
}

INSTANTIATE_TEST_SUITE_P(Seeds, Seeded, ::testing::Values(11, 12, 13, 14));

TEST(Manipulators, WorldSpaceMovesAreInTheCameraFrame) {
  auto q0 = looking_at(Vec3(10, 5, 2), kA);
  const auto fwd = desired_pose(request(Kind::Forward, q0, Vec2(1, 0))).pose;
  const Vec3 heading(-std::sin(q0.yaw), std::cos(q0.yaw), 0);
  EXPECT_NEAR((fwd.position - q0.position - heading).norm(), 0, 1e-12);
  const auto left = desired_pose(request(Kind::Left, q0, Vec2(1, 0))).pose;
  const auto rot = geometry::camera_rotation(0, 0, q0.yaw, q0.tilt);
  EXPECT_NEAR((left.position - q0.position + rot.col(0)).norm(), 0, 1e-12) << "left is -x_c";
  const auto up = desired_pose(request(Kind::Up, q0, Vec2(0.5, 0))).pose;
  EXPECT_NEAR(up.position.z() - q0.position.z(), 0.5, 1e-12);
  const auto pan = desired_pose(request(Kind::Pan, q0, Vec2(0.2, 0))).pose;
  EXPECT_NEAR(wrap_angle(pan.yaw - q0.yaw), 0.2, 1e-12);
  EXPECT_EQ(pan.position, q0.position);
  const auto tilt = desired_pose(request(Kind::Tilt, q0, Vec2(10, 0)));
  EXPECT_EQ(tilt.pose.tilt, geometry::kPi / 6) << "clamped to the tilt interval";
  EXPECT_FALSE(tilt.exact);
}

TEST(Manipulators, GimbalTiltKeepsTargetScreenPositionAndDistance) {
  const auto q0 = looking_at(Vec3(10, 5, 2), kA);
  for (double lambda : {-0.6, -0.3, 0.0, 0.2}) {
    auto r = request(Kind::GimbalTilt, q0, Vec2(lambda, 0));
    const auto out = desired_pose(r).pose;
    EXPECT_NEAR(out.tilt, lambda, 1e-12);
    EXPECT_NEAR((screen(r, out, 0) - screen(r, q0, 0)).norm(), 0, 1e-9);
    EXPECT_NEAR((out.position - kA).norm(), (q0.position - kA).norm(), 1e-9);
  }
  auto fixed = request(Kind::GimbalTilt, q0, Vec2(0.3, 0));
  fixed.drone.tilt = {0, 0};
  const auto out = desired_pose(fixed);
  EXPECT_EQ(out.pose.tilt, 0) << "a drone without a gimbal keeps tilt 0";
  EXPECT_FALSE(out.exact);
}

TEST(Manipulators, SingleTargetPositionOnlyReorients) {
  const auto q0 = looking_at(Vec3(10, 5, 2), kA);
  auto r = request(Kind::Position, q0, Vec2(0.3, -0.2));
  r.targets = {kA};
  const auto out = desired_pose(r).pose;
  EXPECT_EQ(out.position, q0.position);
  EXPECT_NEAR((screen(r, out, 0) - Vec2(0.3, -0.2)).norm(), 0, 1e-9);
}

TEST(Manipulators, BadRequestsAreRefusedWithASentence) {
  const auto q0 = looking_at(Vec3(10, 5, 2), kA);
  auto expect_status = [](Request r, dronecine::Status s) {
    try {
      desired_pose(r);
      ADD_FAILURE() << "accepted";
    } catch (const dronecine::Error& e) {
      EXPECT_EQ(e.status(), s) << e.what();
      EXPECT_GT(std::string(e.what()).size(), 15u);
    }
  };
  auto r = request(Kind::Dolly, q0, Vec2(-1, 0));
  expect_status(r, dronecine::Status::InvalidArgument);
  r = request(Kind::Position, q0, Vec2(NAN, 0));
  expect_status(r, dronecine::Status::InvalidArgument);
  r = request(Kind::Position, q0);
  r.selected = 2;
  expect_status(r, dronecine::Status::InvalidArgument);
  r = request(Kind::ViewAngle, q0);
  r.targets = {kA, kA};
  expect_status(r, dronecine::Status::Degenerate);
  r = request(Kind::Dolly, q0, Vec2(2, 0));
  r.targets.clear();
  expect_status(r, dronecine::Status::InvalidArgument);
  r = request(Kind::Forward, q0, Vec2(1, 0));
  r.drone.camera.fov_h = 4;
  expect_status(r, dronecine::Status::InvalidArgument);
}
