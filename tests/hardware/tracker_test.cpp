#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "dronecine_hw/clock.hpp"
#include "dronecine_hw/bvh.hpp"
#include "dronecine_hw/tracker.hpp"

using namespace dronecine::hw;

namespace {

TrackerPacket pose(uint32_t id, double t, Eigen::Vector3d p, BodyKind kind = BodyKind::Drone) {
  TrackerPacket k;
  k.body = {kind, id};
  k.timestamp = t;
  k.position = p;
  return k;
}

struct UdpRig {
  FakeClock clock{100.0};
  UdpTrackerSource source;
  UdpSocket sender{Endpoint{"127.0.0.1", 0}};
  explicit UdpRig(UdpTrackerConfig c = {}) : source(c) {}
  void send(const std::vector<uint8_t>& b) { sender.send_to(Endpoint{"127.0.0.1", source.port()}, b); }
  void send(const TrackerPacket& p) { send(encode_tracker_packet(p)); }
};

std::string temp_file(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("dronecine_hw_" + std::to_string(::getpid()) + "_" + name);
  std::ofstream(path) << text;
  return path.string();
}

}  // namespace

TEST(TrackerPacket, LayoutIsTheDocumentedOne) {
  TrackerPacket p = pose(7, 12.5, {1, 2, 3}, BodyKind::Target);
  const auto b = encode_tracker_packet(p);
  ASSERT_EQ(b.size(), kTrackerRecordSize);
  EXPECT_EQ(std::string(b.begin(), b.begin() + 4), "DCTP");
  EXPECT_EQ(b[4], 1);  // version
  EXPECT_EQ(b[6], 1);  // kind target
  EXPECT_EQ(b[8], 7);  // body id
  double t, x, qw;
  std::memcpy(&t, b.data() + 12, 8);
  std::memcpy(&x, b.data() + 20, 8);
  std::memcpy(&qw, b.data() + 44, 8);
  EXPECT_EQ(t, 12.5);
  EXPECT_EQ(x, 1.0);
  EXPECT_EQ(qw, 1.0);
  TrackerPacket back;
  ASSERT_EQ(decode_tracker_record(b.data(), back), TrackerError::None);
  EXPECT_EQ(back.body, p.body);
  EXPECT_EQ(back.position, p.position);
}

TEST(UdpTracker, AcceptsGoodPosesAndCountsEveryKindOfBadOne) {
  UdpTrackerConfig c;
  c.synchronised_clocks = true;
  UdpRig r(c);
  const double t = r.clock.now();
  r.send(pose(1, t - 0.01, {1, 2, 1}));
  auto bad_magic = encode_tracker_packet(pose(1, t, {1, 2, 1}));
  bad_magic[0] = 'X';
  r.send(bad_magic);
  auto bad_version = encode_tracker_packet(pose(1, t, {1, 2, 1}));
  bad_version[4] = 9;
  r.send(bad_version);
  auto bad_kind = encode_tracker_packet(pose(1, t, {1, 2, 1}));
  bad_kind[6] = 7;
  r.send(bad_kind);
  r.send(pose(1, t, {NAN, 2, 1}));
  TrackerPacket q = pose(1, t, {1, 2, 1});
  q.orientation = Eigen::Quaterniond(2, 0, 0, 0);
  r.send(q);
  r.send(std::vector<uint8_t>(50, 0));                 // wrong size
  r.send(pose(1, t - 0.02, {1, 2, 1}));                // older than the accepted one
  r.send(pose(2, t - 0.5, {1, 2, 1}));                 // 500 ms old on arrival: late
  r.source.poll(t);
  const auto& s = r.source.stats();
  EXPECT_EQ(s.accepted, 1);
  EXPECT_EQ(s.bad_magic, 1);
  EXPECT_EQ(s.bad_version, 1);
  EXPECT_EQ(s.bad_kind, 1);
  EXPECT_EQ(s.non_finite, 1);
  EXPECT_EQ(s.bad_quaternion, 1);
  EXPECT_EQ(s.bad_size, 1);
  EXPECT_EQ(s.out_of_order, 1);
  EXPECT_EQ(s.late, 1);
  EXPECT_EQ(s.rejected(), 8);
  EXPECT_TRUE(r.source.body({BodyKind::Drone, 1}, t));
  EXPECT_FALSE(r.source.body({BodyKind::Drone, 2}, t));
}

TEST(UdpTracker, SeveralRecordsPerDatagram) {
  UdpTrackerConfig c;
  c.synchronised_clocks = true;
  UdpRig r(c);
  std::vector<uint8_t> b;
  for (uint32_t id = 0; id < 3; ++id) {
    auto rec = encode_tracker_packet(pose(id, r.clock.now(), {double(id), 0, 1}, BodyKind::Obstacle));
    b.insert(b.end(), rec.begin(), rec.end());
  }
  r.send(b);
  r.source.poll(r.clock.now());
  EXPECT_EQ(r.source.stats().accepted, 3);
  EXPECT_EQ(r.source.bodies().size(), 3u);
}

TEST(UdpTracker, LatencyCompensationExtrapolatesAtConstantVelocity) {
  UdpTrackerConfig c;
  c.latency.fixed_latency = 0.02;
  UdpRig r(c);
  // The sender's clock is 1000 s ahead of ours; a body moving at 1 m/s along x.
  const double skew = 1000;
  for (int i = 0; i < 5; ++i) {
    r.send(pose(4, r.clock.now() + skew, {0.01 * i, 0, 1}));
    r.source.poll(r.clock.now());
    r.clock.advance(0.01);
  }
  ASSERT_TRUE(r.source.clock_offset());
  EXPECT_NEAR(*r.source.clock_offset(), -skew, 1e-6);
  const auto b = r.source.body({BodyKind::Drone, 4}, r.clock.now());
  ASSERT_TRUE(b);
  EXPECT_NEAR(b->velocity.x(), 1.0, 1e-6);
  // Last pose x = 0.04, measured 10 ms ago, plus 20 ms fixed latency -> 0.07.
  EXPECT_NEAR(b->position.x(), 0.07, 1e-6);
  // Extrapolation is capped: a second later it has not flown off a metre.
  const auto far = r.source.body({BodyKind::Drone, 4}, r.clock.now() + 1.0);
  EXPECT_NEAR(far->position.x(), 0.04 + LatencyConfig{}.max_extrapolation, 1e-6);
}

TEST(UdpTracker, DelayedPacketIsLateAgainstTheBestPath) {
  UdpRig r;  // clocks not synchronised: offset from the fastest packet
  r.send(pose(1, 0.0, {0, 0, 1}));
  r.source.poll(r.clock.now());
  r.clock.advance(0.1);
  r.send(pose(1, 0.1, {0, 0, 1}));  // same path delay: fine
  r.source.poll(r.clock.now());
  r.clock.advance(0.1);
  r.send(pose(1, 0.12, {0, 0, 1}));  // arrives 80 ms later than the path allows
  r.source.poll(r.clock.now());
  EXPECT_EQ(r.source.stats().accepted, 2);
  EXPECT_EQ(r.source.stats().late, 1);
}

TEST(ReplayTracker, CsvRecordingPlaysBackWithInterpolation) {
  const auto path = temp_file("rec.csv",
                              "time,kind,id,x,y,z,qw,qx,qy,qz\n"
                              "0.0,target,1,0,0,1.7,1,0,0,0\n"
                              "1.0,target,1,2,0,1.7,1,0,0,0\n"
                              "0.0,drone,0,5,5,1,1,0,0,0\n"
                              "2.0,drone,0,5,5,2,1,0,0,0\n");
  auto tracks = load_csv_tracks(path);
  ASSERT_EQ(tracks.size(), 2u);
  ReplayConfig rc;
  rc.start_time = 10.0;
  ReplayTrackerSource src(tracks, rc);
  EXPECT_DOUBLE_EQ(src.duration(), 2.0);
  src.poll(10.5);
  auto t = src.body({BodyKind::Target, 1}, 10.5);
  ASSERT_TRUE(t);
  EXPECT_NEAR(t->position.x(), 1.0, 1e-9);
  EXPECT_NEAR(t->velocity.x(), 2.0, 1e-9);
  auto d = src.body({BodyKind::Drone, 0}, 10.5);
  EXPECT_NEAR(d->position.z(), 1.25, 1e-9);
  EXPECT_FALSE(src.finished(11.9));
  EXPECT_TRUE(src.finished(12.1));
  std::filesystem::remove(path);
}

TEST(ReplayTracker, CsvErrorsNameFileAndLine) {
  const auto path = temp_file("bad.csv", "time,kind,id,x,y,z\n0,target,1,0,0,1\n0.5,robot,1,0,0,1\n");
  try {
    load_csv_tracks(path);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(":3"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("robot"), std::string::npos) << e.what();
  }
  const auto back = temp_file("back.csv", "time,kind,id,x,y,z\n1,target,1,0,0,1\n0.5,target,1,0,0,1\n");
  EXPECT_THROW(load_csv_tracks(back), std::runtime_error);
  EXPECT_THROW(load_csv_tracks("/nonexistent/rec.csv"), std::runtime_error);
  std::filesystem::remove(path);
  std::filesystem::remove(back);
}

TEST(ReplayTracker, BvhHipsAndHeadFromTheCmuWalk) {
  const std::string file = std::string(DC_SAMPLES_DIR) + "/mocap/cmu_131_01_walk.bvh";
  const Track hips = load_bvh_track(file, "Hips");
  const Track head = load_bvh_track(file, "Head");
  ASSERT_EQ(hips.size(), 995u);
  ASSERT_EQ(head.size(), hips.size());
  EXPECT_NEAR(hips[1].t, 1.0 / 120, 1e-5);
  // First frame Hips (0.295, 0.954, -1.913) in Y-up -> (0.295, 1.913, 0.954) in Z-up.
  EXPECT_NEAR(hips[0].position.x(), 0.295202, 1e-6);
  EXPECT_NEAR(hips[0].position.y(), 1.913373, 1e-6);
  EXPECT_NEAR(hips[0].position.z(), 0.953915, 1e-6);
  // The Head joint sits 0.405 m of spine offsets above the Hips: never further away than
  // that, and with Z up it stays clearly above them while walking.
  for (std::size_t i = 0; i < hips.size(); i += 50) {
    EXPECT_LE((head[i].position - hips[i].position).norm(), 0.4055) << "frame " << i;
    EXPECT_GT(head[i].position.z() - hips[i].position.z(), 0.25) << "frame " << i;
  }
  // A walk: the hips travel more than a metre on the floor plane.
  EXPECT_GT((hips.back().position - hips.front().position).head<2>().norm(), 1.0);
  std::map<BodyKey, Track> tracks{{{BodyKind::Target, 0}, head}};
  ReplayTrackerSource src(tracks);
  src.poll(2.0);
  ASSERT_TRUE(src.body({BodyKind::Target, 0}, 2.0));
  EXPECT_THROW(load_bvh_track(file, "Tail"), std::runtime_error);
}

TEST(Bvh, OneReaderForTrackAndClip) {
  // The tracker's track is the clip's forward kinematics, frame by frame (one reader, shared
  // with the host's scripted actors), and End Sites are joints named after their parent.
  const std::string file = std::string(DC_SAMPLES_DIR) + "/mocap/cmu_131_01_walk.bvh";
  const BvhClip clip = BvhClip::load(file);
  const Track head = load_bvh_track(file, "Head");
  ASSERT_EQ(static_cast<int>(head.size()), clip.frame_count());
  const int j = clip.joint("Head");
  ASSERT_GE(j, 0);
  for (int f = 0; f < clip.frame_count(); f += 97) EXPECT_LT((head[f].position - clip.position(j, f)).norm(), 1e-12);
  EXPECT_GE(clip.joint("Head_End"), 0);
  EXPECT_GT(clip.position(clip.joint("Head_End"), 0).z(), clip.position(j, 0).z()) << "the head's end site is above it";
}

TEST(Bvh, HugeCountsAreErrorsNotOverflows) {
  const std::string head = "HIERARCHY\nROOT Hips\n{\nOFFSET 0 0 0\nCHANNELS 3 Xposition Yposition Zposition\n}\nMOTION\n";
  for (const char* frames : {"Frames: 99999999999\nFrame Time: 0.01\n0 0 0\n", "Frames: 2.5\nFrame Time: 0.01\n0 0 0\n",
                             "Frames: -3\nFrame Time: 0.01\n0 0 0\n"}) {
    const auto path = temp_file("huge.bvh", head + frames);
    try {
      BvhClip::load(path);
      ADD_FAILURE() << "accepted: " << frames;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("frame count"), std::string::npos) << e.what();
    }
    std::filesystem::remove(path);
  }
}

TEST(ReplayTracker, TruncatedBvhIsAnErrorNotACrash) {
  const auto path = temp_file("cut.bvh", "HIERARCHY\nROOT Hips\n{\nOFFSET 0 0 0\nCHANNELS 6 Xposition Yposition "
                                         "Zposition Zrotation Yrotation Xrotation\n}\nMOTION\nFrames: 3\nFrame Time: "
                                         "0.01\n0 1 0 0 0 0\n0 1");
  EXPECT_THROW(load_bvh_track(path), std::runtime_error);
  std::filesystem::remove(path);
}
