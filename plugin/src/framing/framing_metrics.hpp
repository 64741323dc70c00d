#pragma once
// Framing error metrics (the three distances the paper plots, section 8): screen position,
// on-screen size and view angle of each target against a framing request, each 0 when they
// match and 2 when opposite, averaged over targets; plus per-target visibility.
#include <span>
#include <vector>

#include "geometry/camera.hpp"

namespace dronecine::scene {
class Scene;
}

namespace dronecine::framing {

using geometry::Vec2;
using geometry::Vec3;

struct FramedTarget {
  Vec3 position = Vec3::Zero();  // metres, world frame: the point framed (e.g. the head)
  double radius = 0.3;           // metres, > 0: the sphere whose image is the target's size
  double yaw = 0;                // facing direction, radians (0 faces +Y, like the camera)
};

// What the request asks of one target.
struct TargetSpec {
  Vec2 screen = Vec2::Zero();  // normalised screen position in [-1,1]^2
  double size = 0.2;           // image diameter as a fraction of the screen height, > 0
  // View angle: the direction from the target to the camera in the target's frame.
  double view_azimuth = 0;     // radians, 0 in front, > 0 towards the target's left (CCW from above)
  double view_elevation = 0;   // radians, > 0 seen from above
};

struct TargetMetrics {
  Vec2 screen = Vec2::Zero();
  double size = 0;
  double view_azimuth = 0, view_elevation = 0;
  double position_distance = 0;  // |screen - wanted| / sqrt 2, clamped to 2; 2 if behind
  double size_distance = 0;      // 2 |s - s*| / (s + s*)
  double view_distance = 0;      // 1 - cos(angle between actual and wanted view directions)
  bool on_screen = false;        // in the frustum (in front, inside [-1,1]^2, near..far)
  bool unoccluded = true;        // no static geometry or obstacle on the sight line
  bool occlusion_tested = false; // false when no scene was given
};

struct FramingMetrics {
  double position = 0, size = 0, view_angle = 0;  // means over targets, each in [0, 2]
  std::vector<TargetMetrics> targets;
};

void validate(const FramedTarget& t, size_t index);
void validate(const TargetSpec& s, size_t index);

// Throws InvalidArgument for mismatched counts, an empty list or bad values. scene may be null:
// occlusion is then not tested.
FramingMetrics evaluate_framing(const geometry::CameraModel& cam, const geometry::DroneConfig& q,
                                std::span<const FramedTarget> targets, std::span<const TargetSpec> request,
                                const scene::Scene* scene);

}  // namespace dronecine::framing
