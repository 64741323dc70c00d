// Through-the-lens and world-space manipulators (dc_manipulate) against the loaded scene.
#include "api/firewall.hpp"
#include "manipulate/manipulate.hpp"

using namespace dronecine;
using namespace dronecine::api;

static_assert(static_cast<int>(manipulate::Kind::GimbalTilt) == DC_MANIP_GIMBAL_TILT);
static_assert(static_cast<int>(manipulate::Kind::ViewAngle) == DC_MANIP_VIEW_ANGLE);
static_assert(static_cast<int>(manipulate::ControlSpace::ExternalB) == DC_REGION_EXTERNAL_B);
static_assert(static_cast<int>(manipulate::ControlSpace::ExternalA) == DC_REGION_EXTERNAL_A);

namespace {

// Yaw is periodic; beyond this many radians a double no longer resolves a 1e-9 rad turn.
constexpr double kMaxYaw = 1e6;

geometry::DroneConfig to_config(const dc_manipulation_pose& p, const char* name) {
  geometry::DroneConfig q;
  q.position = to_vec(p.position, (std::string(name) + ".position").c_str());
  require_finite(p.yaw, (std::string(name) + ".yaw").c_str());
  require_finite(p.tilt, (std::string(name) + ".tilt").c_str());
  // A gimbal cannot look past straight up or down; beyond that the manipulators' pitch
  // arithmetic no longer describes a camera.
  if (!(std::abs(p.tilt) <= geometry::kPi / 2))
    fail(Status::InvalidArgument, name, ".tilt must be within [-pi/2, pi/2] radians, got ", p.tilt);
  if (!(std::abs(p.yaw) <= kMaxYaw)) fail(Status::InvalidArgument, name, ".yaw must be within +-", kMaxYaw, " radians, got ", p.yaw);
  q.yaw = p.yaw;
  q.tilt = p.tilt;
  return q;
}

dc_manipulation_pose from_config(const geometry::DroneConfig& q) { return {from_vec(q.position), q.yaw, q.tilt}; }

manipulate::Request to_request(const dc_manipulation& m) {
  if (m.kind < DC_MANIP_VIEW_ANGLE || m.kind > DC_MANIP_GIMBAL_TILT)
    fail(Status::InvalidArgument, "m->kind must be a dc_manipulation_kind in 0..8, got ", m.kind);
  if (m.target_count < 0 || m.target_count > 2)
    fail(Status::InvalidArgument, "m->target_count must be 0, 1 or 2, got ", m.target_count);
  manipulate::Request r;
  r.kind = static_cast<manipulate::Kind>(m.kind);
  const char* names[2] = {"m->targets[0]", "m->targets[1]"};
  for (int32_t i = 0; i < m.target_count; ++i) r.targets.push_back(to_vec(m.targets[i], names[i]));
  r.selected = m.selected;
  require_finite(m.safety_distance, "m->safety_distance");
  require_finite(m.drone_radius, "m->drone_radius");
  require_finite(m.fov_h, "m->fov_h");
  require_finite(m.aspect, "m->aspect");
  require_finite(m.tilt_min, "m->tilt_min");
  require_finite(m.tilt_max, "m->tilt_max");
  r.drone.safety_distance = m.safety_distance;
  r.drone_radius = m.drone_radius;
  r.drone.camera.fov_h = m.fov_h;
  r.drone.camera.aspect = m.aspect;
  r.drone.tilt = {m.tilt_min, m.tilt_max};
  r.start = to_config(m.start, "m->start");
  r.previous = to_config(m.previous, "m->previous");
  require_finite(m.value.x, "m->value.x");
  require_finite(m.value.y, "m->value.y");
  r.value = geometry::Vec2(m.value.x, m.value.y);
  manipulate::validate(r);  // ranges: camera, tilt interval, clearances, selected, degenerate start
  return r;
}

}  // namespace

extern "C" {

DC_API dc_manipulation dc_default_manipulation(void) {
  const manipulate::Request r;
  dc_manipulation m{};
  m.size = sizeof(dc_manipulation);
  m.kind = DC_MANIP_DOLLY;
  m.safety_distance = r.drone.safety_distance;
  m.drone_radius = r.drone_radius;
  m.fov_h = r.drone.camera.fov_h;
  m.aspect = r.drone.camera.aspect;
  m.tilt_min = r.drone.tilt.min;
  m.tilt_max = r.drone.tilt.max;
  m.value = {1.0, 0.0};
  return m;
}

DC_API dc_status dc_manipulate(dc_context* ctx, const dc_manipulation* m, dc_manipulation_result* out) {
  return guarded(ctx, "dc_manipulate", [&] {
    require_settings(m, "m");
    require_settings(out, "out");
    out->moved = out->pushed = out->blocked = out->exact = 0;
    out->control_space = -1;
    out->pose = m->previous;
    const manipulate::Request r = to_request(*m);
    const scene::Scene& sc = require_scene(ctx);
    const manipulate::Result res = manipulate::manipulate(sc, r);
    const bool blocked = res.collision == manipulate::PushPull::Blocked;
    // The core promises valid outputs; a violation is a bug, reported rather than handed out.
    if (!blocked && !manipulate::pose_is_valid(sc, r, res.pose))
      fail(Status::Internal, "the ", manipulate::kind_name(r.kind), " manipulator produced an invalid pose at (",
           res.pose.position.x(), ", ", res.pose.position.y(), ", ", res.pose.position.z(), ")");
    out->pose = from_config(res.pose);
    out->blocked = blocked ? 1 : 0;
    out->pushed = res.collision == manipulate::PushPull::Pushed ? 1 : 0;
    out->exact = res.exact && !blocked ? 1 : 0;
    const double turned = std::remainder(res.pose.yaw - r.previous.yaw, 2 * geometry::kPi);
    const bool moved = (res.pose.position - r.previous.position).norm() > 0 || turned != 0 ||
                       res.pose.tilt != r.previous.tilt;
    out->moved = moved ? 1 : 0;
    if (r.kind == manipulate::Kind::Position && r.targets.size() == 2)
      out->control_space = static_cast<int32_t>(res.space);
  });
}

DC_API const char* dc_manipulation_kind_name(int32_t kind) {
  if (kind < DC_MANIP_VIEW_ANGLE || kind > DC_MANIP_GIMBAL_TILT) return "unknown";
  return manipulate::kind_name(static_cast<manipulate::Kind>(kind));
}

}  // extern "C"
