#pragma once
// Motion-capture input. Every source fills a PoseStore: the newest accepted pose of each body
// (drone, target or obstacle), its velocity from successive poses, and a latency-compensated
// estimate at any local time by constant-velocity extrapolation.
//
// UDP packet (docs/hardware.md has the table), little-endian, 76 bytes per record, 1..16
// records per datagram:
//   u32 magic 0x50544344 ("DCTP") | u16 version 1 | u16 kind (0 drone, 1 target, 2 obstacle)
//   u32 body id | f64 timestamp (s, sender's monotonic clock) | f64 x, y, z (m, world, Z up)
//   f64 qw, qx, qy, qz (body to world, unit)
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "dronecine_hw/udp_socket.hpp"

namespace dronecine::hw {

enum class BodyKind : uint16_t { Drone = 0, Target = 1, Obstacle = 2 };
const char* to_string(BodyKind k);
// "drone" | "target" | "obstacle" or "0" | "1" | "2"; nullopt otherwise.
std::optional<BodyKind> parse_body_kind(const std::string& text);

struct BodyKey {
  BodyKind kind = BodyKind::Target;
  uint32_t id = 0;
  auto operator<=>(const BodyKey&) const = default;
};

struct TrackerPacket {
  BodyKey body;
  double timestamp = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
};

inline constexpr uint32_t kTrackerMagic = 0x50544344;
inline constexpr uint16_t kTrackerVersion = 1;
inline constexpr std::size_t kTrackerRecordSize = 76;
inline constexpr std::size_t kTrackerMaxRecords = 16;

std::vector<uint8_t> encode_tracker_packet(const TrackerPacket& p);

enum class TrackerError { None, BadSize, BadMagic, BadVersion, BadKind, NonFinite, BadQuaternion, OutOfOrder, Late };
const char* to_string(TrackerError e);
// Decodes one 76-byte record.
TrackerError decode_tracker_record(const uint8_t* data, TrackerPacket& out);

struct TrackerStats {
  int accepted = 0;
  int bad_size = 0, bad_magic = 0, bad_version = 0, bad_kind = 0, non_finite = 0, bad_quaternion = 0;
  int out_of_order = 0, late = 0;
  int rejected() const { return bad_size + bad_magic + bad_version + bad_kind + non_finite + bad_quaternion + out_of_order + late; }
  void count(TrackerError e);
};

// A body's state as the host should use it now.
struct TrackedBody {
  BodyKey body;
  double measured_at = 0;  // local clock time the pose describes
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // extrapolated to the query time
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
};

struct LatencyConfig {
  // Latency the timestamps do not show (camera exposure, the mocap's own processing), s.
  double fixed_latency = 0.0;
  // Never extrapolate further than this: beyond it constant velocity is a guess, and the
  // safety supervisor's staleness rules take over.
  double max_extrapolation = 0.2;
};

class PoseStore {
 public:
  explicit PoseStore(LatencyConfig latency = {});
  // measured_at in local time. Rejects (and returns OutOfOrder) a pose not newer than the last.
  TrackerError offer(const BodyKey& body, double measured_at, const Eigen::Vector3d& p, const Eigen::Quaterniond& q,
                     const std::optional<Eigen::Vector3d>& velocity = std::nullopt);
  // The body extrapolated to `now` (plus fixed latency), or nullopt if never seen.
  std::optional<TrackedBody> at(const BodyKey& body, double now) const;
  std::optional<double> last_measured(const BodyKey& body) const;
  std::vector<BodyKey> bodies() const;

 private:
  struct Entry {
    TrackedBody last;
  };
  LatencyConfig latency_;
  std::map<BodyKey, Entry> entries_;
};

class TrackerSource {
 public:
  virtual ~TrackerSource() = default;
  // Takes in whatever arrived (bounded work per call).
  virtual void poll(double now) = 0;
  std::optional<TrackedBody> body(const BodyKey& key, double now) const { return store_.at(key, now); }
  std::optional<double> last_measured(const BodyKey& key) const { return store_.last_measured(key); }
  std::vector<BodyKey> bodies() const { return store_.bodies(); }
  const TrackerStats& stats() const { return stats_; }

 protected:
  explicit TrackerSource(LatencyConfig latency) : store_(latency) {}
  PoseStore store_;
  TrackerStats stats_;
};

struct UdpTrackerConfig {
  Endpoint bind{"127.0.0.1", 0};
  LatencyConfig latency;
  // A record that arrives later than this after the best (lowest-latency) arrival seen is
  // dropped as late: its pose is older than the ones the host already acted on.
  double max_delay = 0.05;
  // True if sender and receiver share a clock (same machine, PTP): timestamps are used as
  // local times. Otherwise the offset is estimated as min(arrival - timestamp).
  bool synchronised_clocks = false;
  int max_datagrams_per_poll = 512;
};

class UdpTrackerSource final : public TrackerSource {
 public:
  explicit UdpTrackerSource(UdpTrackerConfig config);
  void poll(double now) override;
  uint16_t port() const { return socket_.local_port(); }
  // Estimated sender-to-local clock offset (local = sender + offset), if any packet arrived.
  std::optional<double> clock_offset() const { return offset_; }

 private:
  void take(const TrackerPacket& p, double now);
  UdpTrackerConfig config_;
  UdpSocket socket_;
  std::optional<double> offset_;
};

// A recorded track of one body: time from the start of the recording, world frame (Z up).
struct TrackSample {
  double t = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
};
using Track = std::vector<TrackSample>;

// CSV with header "time,kind,id,x,y,z[,qw,qx,qy,qz]" (time in s; kind as parse_body_kind).
// Throws std::runtime_error naming the file and line of the first bad row.
std::map<BodyKey, Track> load_csv_tracks(const std::string& path);

// One joint's world path from a BVH file (e.g. "Hips" root or "Head"), by forward kinematics.
// BVH is Y up: (x, y, z) becomes (x, -z, y); `scale` multiplies lengths (1 for metre files).
Track load_bvh_track(const std::string& path, const std::string& joint = "Hips", double scale = 1.0);

struct ReplayConfig {
  double start_time = 0;  // local time at which the recording's t = 0 plays
  double rate = 1.0;      // playback speed
  bool loop = false;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // added to every position (place the actor)
};

class ReplayTrackerSource final : public TrackerSource {
 public:
  ReplayTrackerSource(std::map<BodyKey, Track> tracks, ReplayConfig config = {}, LatencyConfig latency = {});
  void poll(double now) override;
  double duration() const { return duration_; }
  bool finished(double now) const;

 private:
  std::map<BodyKey, Track> tracks_;
  ReplayConfig config_;
  double duration_ = 0;
};

}  // namespace dronecine::hw
