#pragma once
// Through-the-lens and world-space manipulators (paper section 5) with push/pull collision
// avoidance (5.1). Every manipulation is a pure function of the pose the interaction started
// from, the desired feature value and the scene: manipulating back to the start's features
// gives back the start pose (reversibility). The previous pose only steers push/pull.
#include <vector>

#include "geometry/camera.hpp"
#include "manipulate/push_pull.hpp"
#include "manipulate/search_curve.hpp"
#include "toric/drone_toric_space.hpp"

namespace dronecine::manipulate {

using geometry::DroneConfig;

enum class Kind : int {
  ViewAngle = 0,   // value = (d_phi, d_theta) added to the start's DTS angles
  Position = 1,    // value = new screen position of the selected target (other target kept)
  Dolly = 2,       // value.x = new size / start size of the selected target (> 0)
  Forward = 3,     // value.x metres along the horizontal heading
  Left = 4,        // value.x metres to the camera's left, horizontal
  Up = 5,          // value.x metres along world Z
  Pan = 6,         // value.x radians of yaw (positive turns left)
  Tilt = 7,        // value.x radians added to the view tilt (clamped to the tilt interval)
  GimbalTilt = 8,  // value.x absolute gimbal tilt, radians; the selected target keeps its
                   // screen position and distance (the drone moves on a vertical arc)
};
const char* kind_name(Kind k);

struct Request {
  Kind kind = Kind::Position;
  std::vector<Vec3> targets;  // 0, 1 or 2 (A, B) world positions; through-the-lens kinds need >= 1
  int selected = 0;           // index in targets of the manipulated target
  geometry::DroneModel drone;  // camera, tilt interval, safety distance d_S
  double drone_radius = 0.3;   // metres
  DroneConfig start;           // pose when the interaction began
  DroneConfig previous;        // pose before this step (push/pull keeps the drone near it)
  Vec2 value = Vec2::Zero();   // see Kind
};

struct Result {
  DroneConfig pose;               // roll = pitch = 0, tilt within the interval
  PushPull collision = PushPull::Unchanged;
  bool exact = true;              // false when a clamp (alpha, tilt) means a feature is approximate
  ControlSpace space = ControlSpace::Apex;  // position manipulator: the control space used
};

// Throws Error(InvalidArgument / Degenerate) naming the bad field.
void validate(const Request& r);

// The manipulated pose. Never collides, never leaves the bounds, never comes closer than d_S
// to a target: when push/pull finds no free point the previous pose is returned (Blocked).
Result manipulate(const scene::Scene& sc, const Request& r);

// The pose before push/pull (what the manipulator asks for in free space).
Result desired_pose(const Request& r);

// The surface the view-angle manipulator moves on through p (paper section 5): the Drone
// Toric surface of p when it is convex (#2) or a plane (#3); on the concave (#1) side, the
// "closest convex" leaf (toric::closest_convex: same alpha, d_S grown to r - d/2 so that the
// replacements are planes) that passes through p. These surfaces are nested (one through each
// point), so the leaf is found in closed form and a point a step placed on a leaf gets that
// leaf back: chained steps and their inverses return (docs/manipulators.md).
struct ViewSurface {
  toric::TwoTargets targets;  // d_s is the leaf's (grown) safety distance
  double alpha = 0;           // radians; TwoTargetSurface(targets, alpha) passes through p
  bool leaf = false;          // true: a closest-convex leaf (d_s grown); false: p's own surface
};
ViewSurface view_angle_surface(const toric::TwoTargets& t, const Vec3& p);

// True if q is a valid output: free, inside bounds, >= d_S from targets, zero roll/pitch,
// tilt in range. Tests and the C ABI's self-check use it.
bool pose_is_valid(const scene::Scene& sc, const Request& r, const DroneConfig& q);

}  // namespace dronecine::manipulate
