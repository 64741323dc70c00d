#include "framing/framing_metrics.hpp"

#include <algorithm>
#include <cmath>

#include "common/error.hpp"
#include "scene/scene.hpp"

namespace dronecine::framing {

namespace {

constexpr double kSqrt2 = 1.4142135623730951;

Vec3 view_direction(double yaw, double azimuth, double elevation) {
  const double a = yaw + azimuth;
  return {-std::sin(a) * std::cos(elevation), std::cos(a) * std::cos(elevation), std::sin(elevation)};
}

// Image diameter of a sphere as a fraction of the screen height.
double screen_size(const geometry::CameraModel& cam, double distance, double radius) {
  const double angular = 2 * std::asin(std::min(1.0, radius / std::max(distance, radius)));
  return angular / geometry::fov_v(cam);
}

bool unoccluded(const scene::Scene& sc, const Vec3& eye, const FramedTarget& t) {
  // Stop short of the target's own sphere: a proxy obstacle for the actor must not hide it.
  const Vec3 v = t.position - eye;
  const double dist = v.norm();
  if (dist <= t.radius) return true;
  return sc.segment_visible(eye, eye + v * ((dist - t.radius) / dist));
}

TargetMetrics measure(const geometry::CameraModel& cam, const geometry::DroneConfig& q, const geometry::Frustum& f,
                      const FramedTarget& t, const TargetSpec& want, const scene::Scene* sc) {
  TargetMetrics m;
  const geometry::ScreenPoint s = geometry::project(cam, q, t.position);
  m.screen = s.xy;
  m.on_screen = f.contains(t.position);
  m.position_distance = s.in_front ? std::min(2.0, (s.xy - want.screen).norm() / kSqrt2) : 2.0;
  const Vec3 to_cam = q.position - t.position;
  const double dist = to_cam.norm();
  m.size = screen_size(cam, dist, t.radius);
  m.size_distance = 2 * std::abs(m.size - want.size) / (m.size + want.size);
  if (dist > 0) {
    m.view_elevation = std::asin(std::clamp(to_cam.z() / dist, -1.0, 1.0));
    m.view_azimuth = std::hypot(to_cam.x(), to_cam.y()) > 0
                         ? std::remainder(std::atan2(-to_cam.x(), to_cam.y()) - t.yaw, 2 * geometry::kPi)
                         : 0.0;
  }
  const Vec3 wanted = view_direction(t.yaw, want.view_azimuth, want.view_elevation);
  const Vec3 actual = view_direction(t.yaw, m.view_azimuth, m.view_elevation);
  m.view_distance = std::clamp(1 - wanted.dot(actual), 0.0, 2.0);
  if (sc) {
    m.occlusion_tested = true;
    m.unoccluded = unoccluded(*sc, q.position, t);
  }
  return m;
}

}  // namespace

void validate(const FramedTarget& t, size_t i) {
  if (!geometry::finite(t.position)) fail(Status::InvalidArgument, "target ", i, " position is not finite");
  if (!(t.radius > 0 && std::isfinite(t.radius))) fail(Status::InvalidArgument, "target ", i, " radius must be > 0 metres, got ", t.radius);
  if (!std::isfinite(t.yaw)) fail(Status::InvalidArgument, "target ", i, " yaw is not finite");
}

void validate(const TargetSpec& s, size_t i) {
  if (!(std::isfinite(s.screen.x()) && std::isfinite(s.screen.y())))
    fail(Status::InvalidArgument, "request ", i, " screen position is not finite");
  if (!(s.size > 0 && std::isfinite(s.size))) fail(Status::InvalidArgument, "request ", i, " size must be > 0, got ", s.size);
  if (!(std::isfinite(s.view_azimuth) && std::abs(s.view_elevation) <= geometry::kPi / 2))
    fail(Status::InvalidArgument, "request ", i, " view angle must be finite with |elevation| <= pi/2, got (",
         s.view_azimuth, ", ", s.view_elevation, ")");
}

FramingMetrics evaluate_framing(const geometry::CameraModel& cam, const geometry::DroneConfig& q,
                                std::span<const FramedTarget> targets, std::span<const TargetSpec> request,
                                const scene::Scene* sc) {
  geometry::validate(cam);
  if (!geometry::finite(q.position) || !std::isfinite(q.roll) || !std::isfinite(q.pitch) || !std::isfinite(q.yaw) ||
      !std::isfinite(q.tilt))
    fail(Status::InvalidArgument, "drone configuration is not finite");
  if (targets.empty()) fail(Status::InvalidArgument, "at least one target is needed, got 0");
  if (targets.size() != request.size())
    fail(Status::InvalidArgument, "targets (", targets.size(), ") and request entries (", request.size(), ") differ in count");
  const geometry::Frustum f = geometry::make_frustum(cam, q);
  FramingMetrics out;
  for (size_t i = 0; i < targets.size(); ++i) {
    validate(targets[i], i);
    validate(request[i], i);
    out.targets.push_back(measure(cam, q, f, targets[i], request[i], sc));
    out.position += out.targets.back().position_distance;
    out.size += out.targets.back().size_distance;
    out.view_angle += out.targets.back().view_distance;
  }
  const double n = static_cast<double>(targets.size());
  out.position /= n;
  out.size /= n;
  out.view_angle /= n;
  return out;
}

}  // namespace dronecine::framing
