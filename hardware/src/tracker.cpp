#include "dronecine_hw/tracker.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "wire.hpp"

namespace dronecine::hw {

namespace {

// Mocap systems send unit quaternions in doubles; more than this off unit length means the
// record is garbage, not rounding.
constexpr double kQuaternionNormTolerance = 1e-3;

using wire::get;
using wire::put;

}  // namespace

const char* to_string(BodyKind k) {
  switch (k) {
    case BodyKind::Drone: return "drone";
    case BodyKind::Target: return "target";
    case BodyKind::Obstacle: return "obstacle";
  }
  return "unknown";
}

std::optional<BodyKind> parse_body_kind(const std::string& t) {
  if (t == "drone" || t == "0") return BodyKind::Drone;
  if (t == "target" || t == "1") return BodyKind::Target;
  if (t == "obstacle" || t == "2") return BodyKind::Obstacle;
  return std::nullopt;
}

const char* to_string(TrackerError e) {
  switch (e) {
    case TrackerError::None: return "ok";
    case TrackerError::BadSize: return "bad size";
    case TrackerError::BadMagic: return "bad magic";
    case TrackerError::BadVersion: return "bad version";
    case TrackerError::BadKind: return "bad body kind";
    case TrackerError::NonFinite: return "non-finite value";
    case TrackerError::BadQuaternion: return "quaternion not unit";
    case TrackerError::OutOfOrder: return "out of order";
    case TrackerError::Late: return "late";
  }
  return "unknown";
}

void TrackerStats::count(TrackerError e) {
  switch (e) {
    case TrackerError::None: ++accepted; break;
    case TrackerError::BadSize: ++bad_size; break;
    case TrackerError::BadMagic: ++bad_magic; break;
    case TrackerError::BadVersion: ++bad_version; break;
    case TrackerError::BadKind: ++bad_kind; break;
    case TrackerError::NonFinite: ++non_finite; break;
    case TrackerError::BadQuaternion: ++bad_quaternion; break;
    case TrackerError::OutOfOrder: ++out_of_order; break;
    case TrackerError::Late: ++late; break;
  }
}

std::vector<uint8_t> encode_tracker_packet(const TrackerPacket& p) {
  std::vector<uint8_t> out;
  out.reserve(kTrackerRecordSize);
  put(out, kTrackerMagic);
  put(out, kTrackerVersion);
  put(out, static_cast<uint16_t>(p.body.kind));
  put(out, p.body.id);
  put(out, p.timestamp);
  for (int i = 0; i < 3; ++i) put(out, p.position[i]);
  put(out, p.orientation.w());
  put(out, p.orientation.x());
  put(out, p.orientation.y());
  put(out, p.orientation.z());
  return out;
}

TrackerError decode_tracker_record(const uint8_t* d, TrackerPacket& out) {
  if (get<uint32_t>(d) != kTrackerMagic) return TrackerError::BadMagic;
  if (get<uint16_t>(d + 4) != kTrackerVersion) return TrackerError::BadVersion;
  const uint16_t kind = get<uint16_t>(d + 6);
  if (kind > static_cast<uint16_t>(BodyKind::Obstacle)) return TrackerError::BadKind;
  out.body = {static_cast<BodyKind>(kind), get<uint32_t>(d + 8)};
  out.timestamp = get<double>(d + 12);
  for (int i = 0; i < 3; ++i) out.position[i] = get<double>(d + 20 + 8 * i);
  const double w = get<double>(d + 44), x = get<double>(d + 52), y = get<double>(d + 60), z = get<double>(d + 68);
  out.orientation = Eigen::Quaterniond(w, x, y, z);
  if (!std::isfinite(out.timestamp) || !out.position.allFinite() || !out.orientation.coeffs().allFinite())
    return TrackerError::NonFinite;
  if (std::abs(out.orientation.norm() - 1.0) > kQuaternionNormTolerance) return TrackerError::BadQuaternion;
  out.orientation.normalize();
  return TrackerError::None;
}

PoseStore::PoseStore(LatencyConfig latency) : latency_(latency) {
  if (!std::isfinite(latency.fixed_latency) || latency.fixed_latency < 0 || !std::isfinite(latency.max_extrapolation) ||
      latency.max_extrapolation < 0)
    throw std::invalid_argument("LatencyConfig: fixed_latency " + std::to_string(latency.fixed_latency) +
                                " and max_extrapolation " + std::to_string(latency.max_extrapolation) +
                                " must be finite and >= 0");
}

TrackerError PoseStore::offer(const BodyKey& body, double measured_at, const Eigen::Vector3d& p,
                              const Eigen::Quaterniond& q, const std::optional<Eigen::Vector3d>& velocity) {
  if (!std::isfinite(measured_at) || !p.allFinite() || !q.coeffs().allFinite()) return TrackerError::NonFinite;
  auto it = entries_.find(body);
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  if (it != entries_.end()) {
    const TrackedBody& prev = it->second.last;
    if (measured_at <= prev.measured_at) return TrackerError::OutOfOrder;
    v = (p - prev.position) / (measured_at - prev.measured_at);
  }
  if (velocity) v = *velocity;
  TrackedBody b;
  b.body = body;
  b.measured_at = measured_at;
  b.position = p;
  b.velocity = v.allFinite() ? v : Eigen::Vector3d::Zero();
  b.orientation = q.normalized();
  entries_[body].last = b;
  return TrackerError::None;
}

std::optional<TrackedBody> PoseStore::at(const BodyKey& body, double now) const {
  auto it = entries_.find(body);
  if (it == entries_.end()) return std::nullopt;
  TrackedBody b = it->second.last;
  const double dt = std::clamp(now - b.measured_at + latency_.fixed_latency, 0.0, latency_.max_extrapolation);
  b.position += b.velocity * dt;
  return b;
}

std::optional<double> PoseStore::last_measured(const BodyKey& body) const {
  auto it = entries_.find(body);
  if (it == entries_.end()) return std::nullopt;
  return it->second.last.measured_at;
}

std::vector<BodyKey> PoseStore::bodies() const {
  std::vector<BodyKey> out;
  for (const auto& [k, e] : entries_) out.push_back(k);
  return out;
}

UdpTrackerSource::UdpTrackerSource(UdpTrackerConfig config)
    : TrackerSource(config.latency), config_(config), socket_(config.bind) {
  if (!std::isfinite(config_.max_delay) || config_.max_delay <= 0)
    throw std::invalid_argument("UdpTrackerConfig.max_delay must be positive, got " + std::to_string(config_.max_delay));
  if (config_.max_datagrams_per_poll < 1)
    throw std::invalid_argument("UdpTrackerConfig.max_datagrams_per_poll must be >= 1");
}

void UdpTrackerSource::poll(double now) {
  for (int i = 0; i < config_.max_datagrams_per_poll; ++i) {
    auto d = socket_.receive();
    if (!d) return;
    const std::size_t n = d->bytes.size();
    if (n == 0 || n % kTrackerRecordSize != 0 || n / kTrackerRecordSize > kTrackerMaxRecords) {
      stats_.count(TrackerError::BadSize);
      continue;
    }
    for (std::size_t r = 0; r < n / kTrackerRecordSize; ++r) {
      TrackerPacket p;
      const TrackerError e = decode_tracker_record(d->bytes.data() + r * kTrackerRecordSize, p);
      if (e != TrackerError::None) stats_.count(e);
      else take(p, now);
    }
  }
}

void UdpTrackerSource::take(const TrackerPacket& p, double now) {
  double measured = p.timestamp;
  if (!config_.synchronised_clocks) {
    const double sample = now - p.timestamp;
    offset_ = offset_ ? std::min(*offset_, sample) : sample;
    measured = p.timestamp + *offset_;
  }
  if (now - measured > config_.max_delay) {
    stats_.count(TrackerError::Late);
    return;
  }
  stats_.count(store_.offer(p.body, measured, p.position, p.orientation));
}

}  // namespace dronecine::hw
