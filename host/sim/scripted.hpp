#pragma once
// Scripted motion for the simulator: actors (targets) on waypoint paths or BVH motion capture,
// and dynamic obstacles on waypoint paths. JSON-loadable so scenario files can carry them:
//   waypoint track: {"waypoints": [{"p": [x, y, z], "t": 0}, {"p": [...], "speed": 1.2}, ...],
//                    "loop": false}  (each later waypoint gives its time "t" or the "speed" in m/s
//                    from the previous one; a looping track returns to its first waypoint)
//   target:   a waypoint track, or {"bvh": "file.bvh", "joint": "Head", "offset": [x, y, z],
//             "scale": 1, "loop": true} (a relative path is taken from `base_dir`)
//   obstacle: {"shape": "sphere" | "box" | "capsule", "radius": r, "half_extents": [x, y, z],
//              "half_height": h, "yaw_deg": degrees} plus a waypoint track
#include <Eigen/Core>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "dronecine/dronecine.h"
#include "sim/bvh.hpp"

namespace dronecine::sim {

using Vec3 = Eigen::Vector3d;

class WaypointTrack {
 public:
  struct Waypoint {
    Vec3 position;
    double time;  // s, strictly increasing
  };
  WaypointTrack() = default;
  // At least one waypoint, finite, times strictly increasing (std::invalid_argument otherwise).
  WaypointTrack(std::vector<Waypoint> points, bool loop);
  static WaypointTrack from_json(const nlohmann::json& j);

  Vec3 position(double t) const;
  Vec3 velocity(double t) const;  // of the segment t is on (piecewise constant)
  double duration() const;
  bool loop() const { return loop_; }

 private:
  double local_time(double t) const;
  std::vector<Waypoint> points_;
  bool loop_ = false;
};

// An actor's motion: waypoints or a BVH joint (with an offset, world frame).
class TargetTrack {
 public:
  static TargetTrack waypoints(WaypointTrack track);
  static TargetTrack mocap(std::shared_ptr<const BvhClip> clip, const std::string& joint, Vec3 offset, bool loop);
  static TargetTrack from_json(const nlohmann::json& j, const std::string& base_dir);

  Vec3 position(double t) const;
  Vec3 velocity(double t) const;  // central difference for mocap (half a frame each side)

 private:
  WaypointTrack path_;
  std::shared_ptr<const BvhClip> clip_;
  int joint_ = -1;
  Vec3 offset_ = Vec3::Zero();
  bool loop_ = false;
};

struct ScriptedObstacle {
  dc_obstacle_desc shape;  // centre is replaced by the path's position
  WaypointTrack path;
  static ScriptedObstacle from_json(const nlohmann::json& j);
  dc_vec3 centre(double t) const;
  dc_vec3 velocity(double t) const;  // m/s of the waypoint segment t is on
};

}  // namespace dronecine::sim
