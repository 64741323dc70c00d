#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "dronecine_hw/tracker.hpp"

namespace dronecine::hw {

namespace {

// Guards against a mistaken multi-gigabyte file: 24 h of 120 Hz samples for a few bodies.
constexpr std::size_t kMaxCsvRows = 50'000'000;

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) {
    const auto b = cell.find_first_not_of(" \t\r"), e = cell.find_last_not_of(" \t\r");
    out.push_back(b == std::string::npos ? "" : cell.substr(b, e - b + 1));
  }
  return out;
}

double number(const std::string& cell, const std::string& where) {
  try {
    std::size_t used = 0;
    const double v = std::stod(cell, &used);
    if (used == cell.size() && std::isfinite(v)) return v;
  } catch (const std::exception&) {
  }
  throw std::runtime_error(where + ": '" + cell + "' is not a finite number");
}

Track& track_for(std::map<BodyKey, Track>& tracks, const std::vector<std::string>& c, const std::string& where) {
  const auto kind = parse_body_kind(c[1]);
  if (!kind) throw std::runtime_error(where + ": kind '" + c[1] + "' is not drone, target or obstacle");
  const double id = number(c[2], where);
  if (id < 0 || id > UINT32_MAX || id != std::floor(id)) throw std::runtime_error(where + ": body id '" + c[2] + "' is not a uint32");
  return tracks[BodyKey{*kind, static_cast<uint32_t>(id)}];
}

TrackSample csv_sample(const std::vector<std::string>& c, const std::string& where) {
  TrackSample s;
  s.t = number(c[0], where);
  s.position = {number(c[3], where), number(c[4], where), number(c[5], where)};
  if (c.size() == 10) {
    Eigen::Quaterniond q(number(c[6], where), number(c[7], where), number(c[8], where), number(c[9], where));
    if (q.norm() < 1e-9) throw std::runtime_error(where + ": zero quaternion");
    s.orientation = q.normalized();
  }
  return s;
}

Eigen::Vector3d lerp(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double u) { return a + (b - a) * u; }

}  // namespace

std::map<BodyKey, Track> load_csv_tracks(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open tracker recording '" + path + "'");
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error("tracker recording '" + path + "' is empty");
  const auto header = split_csv(line);
  if (header.size() < 6 || header[0] != "time" || header[1] != "kind" || header[2] != "id")
    throw std::runtime_error("tracker recording '" + path + "': header must be time,kind,id,x,y,z[,qw,qx,qy,qz], got '" +
                             line + "'");
  std::map<BodyKey, Track> tracks;
  std::size_t row = 1;
  while (std::getline(in, line)) {
    ++row;
    if (row > kMaxCsvRows) throw std::runtime_error("tracker recording '" + path + "' has more than 50M rows");
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string where = path + ":" + std::to_string(row);
    const auto c = split_csv(line);
    if (c.size() != 6 && c.size() != 10)
      throw std::runtime_error(where + ": expected 6 or 10 columns, got " + std::to_string(c.size()));
    Track& t = track_for(tracks, c, where);
    TrackSample s = csv_sample(c, where);
    if (!t.empty() && s.t <= t.back().t)
      throw std::runtime_error(where + ": time " + c[0] + " does not increase for this body");
    t.push_back(s);
  }
  if (tracks.empty()) throw std::runtime_error("tracker recording '" + path + "' has no rows");
  return tracks;
}

ReplayTrackerSource::ReplayTrackerSource(std::map<BodyKey, Track> tracks, ReplayConfig config, LatencyConfig latency)
    : TrackerSource(latency), tracks_(std::move(tracks)), config_(config) {
  if (!std::isfinite(config_.rate) || config_.rate <= 0)
    throw std::invalid_argument("ReplayConfig.rate must be positive, got " + std::to_string(config_.rate));
  if (!std::isfinite(config_.start_time) || !config_.offset.allFinite())
    throw std::invalid_argument("ReplayConfig.start_time and offset must be finite");
  for (auto& [key, track] : tracks_) {
    if (track.empty())
      throw std::invalid_argument(std::string("replay track for ") + to_string(key.kind) + " " + std::to_string(key.id) +
                                  " is empty");
    duration_ = std::max(duration_, track.back().t);
  }
}

bool ReplayTrackerSource::finished(double now) const {
  return !config_.loop && (now - config_.start_time) * config_.rate > duration_;
}

void ReplayTrackerSource::poll(double now) {
  double t = (now - config_.start_time) * config_.rate;
  if (t < 0) return;
  if (config_.loop && duration_ > 0) t = std::fmod(t, duration_);
  for (const auto& [key, track] : tracks_) {
    const double tt = std::clamp(t, track.front().t, track.back().t);
    auto hi = std::lower_bound(track.begin(), track.end(), tt, [](const TrackSample& s, double v) { return s.t < v; });
    if (hi == track.end()) hi = std::prev(track.end());
    const auto lo = hi == track.begin() ? hi : std::prev(hi);
    const double span = hi->t - lo->t;
    const double u = span > 0 ? (tt - lo->t) / span : 0.0;
    const Eigen::Vector3d p = lerp(lo->position, hi->position, u) + config_.offset;
    const Eigen::Quaterniond q = lo->orientation.slerp(u, hi->orientation);
    // The recording's own velocity: exact and free of the poll rate's finite differences.
    Eigen::Vector3d v = span > 0 && t <= track.back().t ? Eigen::Vector3d((hi->position - lo->position) / span * config_.rate)
                                                         : Eigen::Vector3d::Zero();
    const TrackerError e = store_.offer(key, now, p, q, v);
    if (e != TrackerError::OutOfOrder) stats_.count(e);  // a repeated poll at the same time is not an error
  }
}

}  // namespace dronecine::hw
