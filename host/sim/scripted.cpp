#include "scripted.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dronecine::sim {

namespace {

Vec3 vec3_of(const nlohmann::json& j, const char* what) {
  if (!j.is_array() || j.size() != 3) throw std::invalid_argument(std::string(what) + " must be an array [x, y, z]");
  Vec3 v(j[0].get<double>(), j[1].get<double>(), j[2].get<double>());
  if (!v.allFinite()) throw std::invalid_argument(std::string(what) + " is not finite");
  return v;
}

double positive(const nlohmann::json& j, const char* key, double fallback) {
  const double v = j.contains(key) ? j.at(key).get<double>() : fallback;
  if (!(v > 0 && std::isfinite(v))) throw std::invalid_argument(std::string("\"") + key + "\" must be > 0");
  return v;
}

}  // namespace

WaypointTrack::WaypointTrack(std::vector<Waypoint> points, bool loop) : points_(std::move(points)), loop_(loop) {
  if (points_.empty()) throw std::invalid_argument("a waypoint track needs at least one waypoint");
  for (size_t i = 0; i < points_.size(); ++i) {
    if (!points_[i].position.allFinite() || !std::isfinite(points_[i].time))
      throw std::invalid_argument("waypoint " + std::to_string(i) + " is not finite");
    if (i > 0 && !(points_[i].time > points_[i - 1].time))
      throw std::invalid_argument("waypoint " + std::to_string(i) + " time must be after the previous one");
  }
  // A loop closes by returning to the start at the mean speed of the open track.
  if (loop_ && points_.size() > 1) {
    double length = 0;
    for (size_t i = 1; i < points_.size(); ++i) length += (points_[i].position - points_[i - 1].position).norm();
    const double span = points_.back().time - points_.front().time;
    const double back = (points_.front().position - points_.back().position).norm();
    const double speed = length > 0 ? length / span : 1.0;
    points_.push_back({points_.front().position, points_.back().time + std::max(back / speed, 1e-3)});
  }
}

WaypointTrack WaypointTrack::from_json(const nlohmann::json& j) {
  if (!j.contains("waypoints") || !j.at("waypoints").is_array())
    throw std::invalid_argument("a track needs a \"waypoints\" array");
  std::vector<Waypoint> pts;
  for (const auto& w : j.at("waypoints")) {
    const Vec3 p = vec3_of(w.at("p"), "waypoint \"p\"");
    double t = 0;
    if (w.contains("t")) t = w.at("t").get<double>();
    else if (!pts.empty()) t = pts.back().time + (p - pts.back().position).norm() / positive(w, "speed", 1.0);
    pts.push_back({p, t});
  }
  return WaypointTrack(std::move(pts), j.value("loop", false));
}

double WaypointTrack::duration() const { return points_.back().time - points_.front().time; }

double WaypointTrack::local_time(double t) const {
  if (!std::isfinite(t)) throw std::invalid_argument("track time is not finite");
  const double t0 = points_.front().time, d = duration();
  if (d <= 0) return t0;
  if (loop_) return t0 + (t - t0) - d * std::floor((t - t0) / d);
  return std::clamp(t, t0, points_.back().time);
}

Vec3 WaypointTrack::position(double t) const {
  const double lt = local_time(t);
  auto it = std::upper_bound(points_.begin(), points_.end(), lt, [](double v, const Waypoint& w) { return v < w.time; });
  if (it == points_.begin()) return points_.front().position;
  if (it == points_.end()) return points_.back().position;
  const auto& a = *(it - 1);
  const auto& b = *it;
  const double w = (lt - a.time) / (b.time - a.time);
  return (1 - w) * a.position + w * b.position;
}

Vec3 WaypointTrack::velocity(double t) const {
  if (points_.size() < 2) return Vec3::Zero();
  const double lt = local_time(t);
  if (!loop_ && (t < points_.front().time || t >= points_.back().time)) return Vec3::Zero();
  auto it = std::upper_bound(points_.begin(), points_.end(), lt, [](double v, const Waypoint& w) { return v < w.time; });
  if (it == points_.begin()) it = points_.begin() + 1;
  if (it == points_.end()) it = points_.end() - 1;
  return (it->position - (it - 1)->position) / (it->time - (it - 1)->time);
}

TargetTrack TargetTrack::waypoints(WaypointTrack track) {
  TargetTrack t;
  t.path_ = std::move(track);
  return t;
}

TargetTrack TargetTrack::mocap(std::shared_ptr<const BvhClip> clip, const std::string& joint, Vec3 offset, bool loop) {
  if (!clip) throw std::invalid_argument("mocap target without a clip");
  TargetTrack t;
  t.joint_ = clip->joint(joint);
  if (t.joint_ < 0) throw std::invalid_argument("the BVH clip has no joint named '" + joint + "'");
  t.clip_ = std::move(clip);
  t.offset_ = offset;
  t.loop_ = loop;
  return t;
}

TargetTrack TargetTrack::from_json(const nlohmann::json& j, const std::string& base_dir) {
  if (!j.contains("bvh")) return waypoints(WaypointTrack::from_json(j));
  std::string file = j.at("bvh").get<std::string>();
  if (!file.empty() && file.front() != '/' && !base_dir.empty()) file = base_dir + "/" + file;
  auto clip = std::make_shared<const BvhClip>(BvhClip::load(file, positive(j, "scale", 1.0)));
  const Vec3 offset = j.contains("offset") ? vec3_of(j.at("offset"), "\"offset\"") : Vec3::Zero();
  return mocap(std::move(clip), j.value("joint", std::string("Head")), offset, j.value("loop", true));
}

Vec3 TargetTrack::position(double t) const {
  return clip_ ? Vec3(clip_->sample(joint_, t, loop_) + offset_) : path_.position(t);
}

Vec3 TargetTrack::velocity(double t) const {
  if (!clip_) return path_.velocity(t);
  const double h = 0.5 * clip_->frame_time();
  return (clip_->sample(joint_, t + h, loop_) - clip_->sample(joint_, t - h, loop_)) / (2 * h);
}

ScriptedObstacle ScriptedObstacle::from_json(const nlohmann::json& j) {
  ScriptedObstacle o{dc_default_obstacle_desc(), WaypointTrack::from_json(j)};
  const std::string shape = j.value("shape", std::string("sphere"));
  if (shape == "sphere") o.shape.kind = DC_SHAPE_SPHERE;
  else if (shape == "box") o.shape.kind = DC_SHAPE_BOX;
  else if (shape == "capsule") o.shape.kind = DC_SHAPE_CAPSULE;
  else throw std::invalid_argument("obstacle \"shape\" must be sphere, box or capsule, got '" + shape + "'");
  o.shape.radius = positive(j, "radius", o.shape.radius);
  o.shape.half_height = j.value("half_height", o.shape.half_height);
  if (j.contains("half_extents")) {
    const Vec3 h = vec3_of(j.at("half_extents"), "\"half_extents\"");
    o.shape.half_extents = {h.x(), h.y(), h.z()};
  }
  o.shape.yaw = j.value("yaw_deg", 0.0) * 3.14159265358979323846 / 180;  // user files use degrees
  return o;
}

dc_vec3 ScriptedObstacle::centre(double t) const {
  const Vec3 p = path.position(t);
  return {p.x(), p.y(), p.z()};
}

dc_vec3 ScriptedObstacle::velocity(double t) const {
  const Vec3 v = path.velocity(t);
  return {v.x(), v.y(), v.z()};
}

}  // namespace dronecine::sim
