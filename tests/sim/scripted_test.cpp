// Waypoint tracks, BVH motion capture and scripted obstacles.
#include <gtest/gtest.h>

#include <fstream>

#include "sim/bvh.hpp"
#include "sim/scripted.hpp"

using namespace dronecine::sim;

namespace {

const std::string kMocap = std::string(DC_SAMPLES_DIR) + "/mocap/";

TEST(WaypointTrack, SpeedsBecomeTimesAndPositionsInterpolate) {
  const auto track = WaypointTrack::from_json(nlohmann::json::parse(
      R"({"waypoints": [{"p": [0, 0, 0]}, {"p": [2, 0, 0], "speed": 1}, {"p": [2, 3, 0], "speed": 3}]})"));
  EXPECT_DOUBLE_EQ(track.duration(), 3.0);
  EXPECT_TRUE(track.position(1.0).isApprox(Vec3(1, 0, 0)));
  EXPECT_TRUE(track.position(2.5).isApprox(Vec3(2, 1.5, 0)));
  EXPECT_TRUE(track.velocity(2.5).isApprox(Vec3(0, 3, 0)));
  EXPECT_TRUE(track.position(99).isApprox(Vec3(2, 3, 0))) << "clamped after the end";
  EXPECT_EQ(track.velocity(99), Vec3::Zero());
}

TEST(WaypointTrack, LoopReturnsToTheStartAndRepeats) {
  const WaypointTrack track({{Vec3(0, 0, 0), 0}, {Vec3(1, 0, 0), 1}}, true);
  EXPECT_DOUBLE_EQ(track.duration(), 2.0);
  for (double t : {0.3, 1.4, 1.9})
    EXPECT_TRUE(track.position(t).isApprox(track.position(t + 2 * 7), 1e-12)) << t;
}

TEST(WaypointTrack, BadTracksAreRefused) {
  EXPECT_THROW(WaypointTrack({}, false), std::invalid_argument);
  EXPECT_THROW(WaypointTrack({{Vec3(0, 0, 0), 1}, {Vec3(1, 0, 0), 1}}, false), std::invalid_argument);
  EXPECT_THROW(WaypointTrack::from_json(nlohmann::json::parse(R"({"waypoints": [{"p": [0, 0]}]})")), std::invalid_argument);
  EXPECT_THROW(ScriptedObstacle::from_json(nlohmann::json::parse(R"({"shape": "cone", "waypoints": [{"p": [0, 0, 0]}]})")),
               std::invalid_argument);
}

TEST(ScriptedObstacle, LoadsShapeAndMoves) {
  const auto o = ScriptedObstacle::from_json(nlohmann::json::parse(
      R"({"shape": "box", "half_extents": [0.5, 1, 1.5], "waypoints": [{"p": [0, 0, 1], "t": 0}, {"p": [4, 0, 1], "t": 2}]})"));
  EXPECT_EQ(o.shape.kind, DC_SHAPE_BOX);
  EXPECT_DOUBLE_EQ(o.shape.half_extents.y, 1.0);
  EXPECT_DOUBLE_EQ(o.centre(1).x, 2.0);
}

class MocapFiles : public ::testing::TestWithParam<const char*> {};

TEST_P(MocapFiles, HeadAboveHipsAtHumanHeightAndTheActorWalks) {
  const auto clip = BvhClip::load(kMocap + GetParam());
  ASSERT_GT(clip.frame_count(), 900);
  EXPECT_NEAR(clip.frame_time(), 1.0 / 120, 1e-5);
  const int hips = clip.joint("Hips"), head = clip.joint("Head");
  ASSERT_GE(hips, 0);
  ASSERT_GE(head, 0);
  for (int f = 0; f < clip.frame_count(); f += 50) {
    const Vec3 h = clip.position(head, f), p = clip.position(hips, f);
    EXPECT_GT(h.z(), p.z() + 0.3) << "Z up: the head is above the hips, frame " << f;
    EXPECT_GT(h.z(), 0.8);  // the actor bends at times
    EXPECT_LT(h.z(), 2.1);
    EXPECT_LT((h - p).head<2>().norm(), 0.4);
  }
  const Vec3 walked = clip.position(hips, clip.frame_count() - 1) - clip.position(hips, 0);
  EXPECT_GT(walked.head<2>().norm(), 1.0) << "start, walk, stop";
  // Walking speed between frames stays human.
  const auto track = TargetTrack::mocap(std::make_shared<const BvhClip>(clip), "Hips", Vec3::Zero(), false);
  for (double t = 0.1; t < clip.duration(); t += 0.25) EXPECT_LT(track.velocity(t).head<2>().norm(), 3.0);
}

INSTANTIATE_TEST_SUITE_P(Cmu131, MocapFiles, ::testing::Values("cmu_131_01_walk.bvh", "cmu_131_02_walk.bvh"));

TEST(Bvh, TargetFromJsonWithOffsetAndLoop) {
  const auto t = TargetTrack::from_json(
      nlohmann::json::parse(R"({"bvh": "cmu_131_01_walk.bvh", "joint": "Head", "offset": [10, 0, 0], "loop": true})"), kMocap);
  const auto clip = BvhClip::load(kMocap + "cmu_131_01_walk.bvh");
  const Vec3 raw = clip.position(clip.joint("Head"), 0);
  EXPECT_TRUE(t.position(0).isApprox(raw + Vec3(10, 0, 0), 1e-12));
  EXPECT_TRUE(t.position(clip.duration() + 0.5).isApprox(t.position(0.5), 1e-9));
}

TEST(Bvh, MalformedFilesAreRefusedWithTheFileNamed) {
  EXPECT_THROW(BvhClip::load("/nonexistent.bvh"), std::runtime_error);
  const std::string bad = std::string(DC_BINARY_DIR) + "/bad_clip.bvh";
  {
    std::ofstream(bad) << "HIERARCHY\nROOT Hips\n{\nOFFSET 0 0 0\nCHANNELS 3 Xposition Yposition Wrotation\n}\n";
  }
  try {
    BvhClip::load(bad);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("Wrotation"), std::string::npos);
  }
}

}  // namespace
