#include "manipulate/manipulate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/error.hpp"
#include "manipulate/aim.hpp"
#include "orientation/feasible_orientation.hpp"
#include "toric/toric_surface.hpp"

namespace dronecine::manipulate {

namespace {

using geometry::kPi;

// Below this a feature counts as kept exactly (radians of roll, or of tilt clamped away).
constexpr double kExactAngle = 1e-6;
// Mean screen error (normalised units) below which a framing counts as kept exactly.
constexpr double kExactScreen = 1e-6;
// Cost of a surface point where the roll-free orientation is undefined (a target at the eye).
constexpr double kUndefinedCost = 1e6;

struct Vertical {
  double floor = -std::numeric_limits<double>::infinity();
  double ceiling = std::numeric_limits<double>::infinity();
};

Vec2 screen_of(const geometry::CameraModel& cam, const DroneConfig& q, const Vec3& p) {
  const auto s = geometry::project(cam, q, p);
  if (!s.in_front)
    fail(Status::Degenerate, "the target at (", p.x(), ", ", p.y(), ", ", p.z(),
         ") is behind the start camera: its screen position is undefined");
  return s.xy;
}

DroneConfig pose_at(const Vec3& p, double yaw, double tilt) {
  DroneConfig q;
  q.position = p;
  q.yaw = wrap_angle(yaw);
  q.tilt = tilt;
  return q;
}

// (phi, theta) moved by a delta, folded back into [-1, 1]^2: past phi = +-1 the viewpoint goes
// over (under) the targets onto the other side of the line of interest; theta wraps at +-1
// (both ends are the view from behind A).
toric::DtsCoord fold(toric::DtsCoord c) {
  c.phi = std::remainder(c.phi, 4.0);
  if (c.phi > 1) c.phi = 2 - c.phi, c.theta = -c.theta;
  if (c.phi < -1) c.phi = -2 - c.phi, c.theta = -c.theta;
  c.theta = std::remainder(c.theta, 2.0);
  return c;
}

toric::DtsCoord add(toric::DtsCoord c, const Vec2& d) {
  c.phi += d.x(), c.theta += d.y();
  return c;
}

// Feasible orientation (Algorithm 1, orientation module) keeping both start screen positions
// as well as zero roll allows.
void aim_two(const Request& r, const Vec3& p, const Vec2& sa, const Vec2& sb, Result& out) {
  const Vec2 desired[2] = {sa, sb};
  const auto o = orientation::solve_orientation(p, r.targets, desired, r.drone.camera, r.drone.tilt);
  out.exact = out.exact && o.mean_screen_error < kExactScreen;
  out.pose = pose_at(p, o.orientation.yaw, o.orientation.tilt);
}

void aim_selected(const Request& r, const Vec3& p, const Vec2& s, Result& out) {
  const auto yt = aim_one(r.drone.camera, r.drone.tilt, p, r.targets[r.selected], s);
  if (!yt) fail(Status::Degenerate, "the drone position coincides with the selected target");
  out.exact = out.exact && yt->exact;
  out.pose = pose_at(p, yt->yaw, yt->tilt);
}

Result view_angle(const Request& r) {
  Result out;
  const Vec2 d = r.value;
  if (r.targets.size() == 1) {
    const toric::OneTarget one{r.targets[0], 0.0, r.drone.safety_distance};
    const Vec2 s = screen_of(r.drone.camera, r.start, r.targets[0]);
    aim_selected(r, toric::dts_to_world(one, fold(add(toric::world_to_dts(one, r.start.position), d))), s, out);
    return out;
  }
  const toric::TwoTargets t{r.targets[0], r.targets[1], r.drone.safety_distance};
  const Vec2 sa = screen_of(r.drone.camera, r.start, t.a), sb = screen_of(r.drone.camera, r.start, t.b);
  // Paper section 5: a concave (#1) surface makes the nearer target's size jump near the
  // alignment; the closest convex surface (#3) keeps the motion C1. The view surfaces are
  // nested (a foliation), so the one through the start is a function of the start alone and a
  // step that lands on it finds it again: chained steps and their inverses stay on one surface.
  const ViewSurface v = view_angle_surface(t, r.start.position);
  const toric::TwoTargetSurface surface(v.targets, v.alpha);
  // phi and theta are angles about the targets' axis and midpoint: the same on every surface.
  const toric::DtsCoord c = fold(add(toric::world_to_dts(t, r.start.position), d));
  aim_two(r, surface.point(c.phi, c.theta), sa, sb, out);
  return out;
}

// Floor/ceiling ellipse of one half of the (phi, theta) space of a surface (paper section 5:
// with targets at equal heights the positions outside [floor, ceiling] are ellipses centred at
// the apex top and bottom). `room` is the height available above (below) the targets' axis.
ForbiddenEllipse forbidden(const toric::TwoTargetSurface& s, double room) {
  const double peak = s.section_point(kPi / 2).y();
  if (!(room < peak)) return {};
  if (room <= 0) return {0.5, 1.0};
  ForbiddenEllipse e;
  e.a_phi = 1 - 2 / kPi * std::asin(room / peak);
  double lo = 0, hi = kPi / 2;  // section height grows from behind B (0) to the apex
  for (int i = 0; i < 60; ++i) {
    const double m = 0.5 * (lo + hi);
    (s.section_point(m).y() < room ? lo : hi) = m;
  }
  e.a_theta = 0.5 - lo / kPi;
  return e;
}

double position_cost(const Request& r, const toric::TwoTargetSurface& surf, const Vec2& sa, const Vec2& sb,
                     const Vertical& v, const PhiTheta& pt) {
  const Vec3 p = surf.point(pt.phi, pt.theta);
  const auto R = roll_free_rotation(r.drone.camera, p, r.targets[0], r.targets[1], sa, sb);
  if (!R) return kUndefinedCost;
  const double roll = roll_of(*R);
  const double pitch = yaw_pitch_of(*R).y();
  const double excess = pitch - r.drone.tilt.clamp(pitch);
  const double lo = v.floor + r.drone_radius, hi = v.ceiling - r.drone_radius;
  const double height = std::max({0.0, p.z() - hi, lo - p.z()});
  return roll * roll + excess * excess + height * height;
}

Result position(const Request& r, const Vertical& v) {
  Result out;
  if (r.targets.size() == 1) {  // one target: re-aiming from where the drone is is enough
    aim_selected(r, r.start.position, r.value, out);
    return out;
  }
  const toric::TwoTargets t{r.targets[0], r.targets[1], r.drone.safety_distance};
  Vec2 s[2] = {screen_of(r.drone.camera, r.start, t.a), screen_of(r.drone.camera, r.start, t.b)};
  s[r.selected] = r.value;
  const toric::DtsCoord c0 = toric::world_to_dts(t, r.start.position);
  // The surface searched is the start's, shifted by the change of the targets' screen angle:
  // on the toric part that is the surface of the new angle; on a safety replacement (where the
  // DTS alpha is not the seen angle) an unchanged composition keeps the start's surface.
  const auto& cam = r.drone.camera;
  const double seen = toric::alpha_from_screen(screen_of(cam, r.start, t.a), screen_of(cam, r.start, t.b), cam.fov_h, cam.aspect);
  const double wanted = c0.alpha + toric::alpha_from_screen(s[0], s[1], cam.fov_h, cam.aspect) - seen;
  const double alpha = std::clamp(wanted, toric::kMinAlpha, toric::max_alpha(t));
  out.exact = std::abs(alpha - wanted) < kExactAngle;
  const toric::TwoTargetSurface surf(t, alpha);
  const double axis_z = 0.5 * (t.a.z() + t.b.z());
  const ForbiddenEllipse above = forbidden(surf, v.ceiling - r.drone_radius - axis_z);
  const ForbiddenEllipse below = forbidden(surf, axis_z - v.floor - r.drone_radius);
  const SearchCurve curve = make_search_curve(c0.phi, c0.theta, above, below);
  out.space = curve.space;
  const CurveMinimum best =
      minimise_on_curve(curve, [&](const PhiTheta& pt) { return position_cost(r, surf, s[0], s[1], v, pt); });
  aim_selected(r, surf.point(best.point.phi, best.point.theta), r.value, out);
  // Behind a target (safety replacements) a zero-roll point may still miss the other target.
  const int other = 1 - r.selected;
  const Vec2 shown = geometry::project(cam, out.pose, r.targets[other]).xy;
  out.exact = out.exact && (shown - s[other]).norm() < kExactScreen * 1e3;
  return out;
}

Result dolly(const Request& r) {
  const double ratio = r.value.x();
  if (!(ratio > 0 && std::isfinite(ratio))) fail(Status::InvalidArgument, "dolly size ratio must be > 0, got ", ratio);
  const Vec3& T = r.targets[r.selected];
  Result out;
  // Projected size is inversely proportional to distance; along the ray to the target the
  // target's screen position is unchanged.
  out.pose = pose_at(T + (r.start.position - T) / ratio, r.start.yaw, r.start.tilt);
  return out;
}

Result gimbal_tilt(const Request& r) {
  Result out;
  const double tilt = r.drone.tilt.clamp(r.value.x());
  out.exact = std::abs(tilt - r.value.x()) < kExactAngle;
  if (r.targets.empty()) {
    out.pose = pose_at(r.start.position, r.start.yaw, tilt);
    return out;
  }
  const Vec3& T = r.targets[r.selected];
  const Vec2 s = screen_of(r.drone.camera, r.start, T);
  const Vec3 ray = geometry::view_ray(r.drone.camera, geometry::camera_rotation(0, 0, r.start.yaw, tilt), s).normalized();
  out.pose = pose_at(T - (r.start.position - T).norm() * ray, r.start.yaw, tilt);
  return out;
}

Result world_space(const Request& r) {
  const DroneConfig& q = r.start;
  const Vec3 heading(-std::sin(q.yaw), std::cos(q.yaw), 0), left(-std::cos(q.yaw), -std::sin(q.yaw), 0);
  const double x = r.value.x();
  Result out;
  switch (r.kind) {
    case Kind::Forward: out.pose = pose_at(q.position + x * heading, q.yaw, q.tilt); break;
    case Kind::Left: out.pose = pose_at(q.position + x * left, q.yaw, q.tilt); break;
    case Kind::Up: out.pose = pose_at(q.position + Vec3(0, 0, x), q.yaw, q.tilt); break;
    case Kind::Pan: out.pose = pose_at(q.position, q.yaw + x, q.tilt); break;
    case Kind::Tilt: {
      const double tilt = r.drone.tilt.clamp(q.tilt + x);
      out.exact = std::abs(tilt - (q.tilt + x)) < kExactAngle;
      out.pose = pose_at(q.position, q.yaw, tilt);
      break;
    }
    default: fail(Status::Internal, "world_space called for ", kind_name(r.kind));
  }
  out.pose.tilt = r.drone.tilt.clamp(out.pose.tilt);
  return out;
}

Result desired_in(const Request& r, const Vertical& v) {
  validate(r);
  switch (r.kind) {
    case Kind::ViewAngle: return view_angle(r);
    case Kind::Position: return position(r, v);
    case Kind::Dolly: return dolly(r);
    case Kind::GimbalTilt: return gimbal_tilt(r);
    default: return world_space(r);
  }
}

bool needs_targets(Kind k) { return k == Kind::ViewAngle || k == Kind::Position || k == Kind::Dolly; }

void require_finite(const Vec3& v, const char* name) {
  if (!geometry::finite(v)) fail(Status::InvalidArgument, name, " is not finite (", v.x(), ", ", v.y(), ", ", v.z(), ")");
}

void require_pose(const DroneConfig& q, const char* name) {
  require_finite(q.position, name);
  if (!(std::isfinite(q.yaw) && std::isfinite(q.tilt) && std::isfinite(q.roll) && std::isfinite(q.pitch)))
    fail(Status::InvalidArgument, name, " has a non-finite angle (yaw ", q.yaw, ", tilt ", q.tilt, ")");
}

}  // namespace

const char* kind_name(Kind k) {
  switch (k) {
    case Kind::ViewAngle: return "view_angle";
    case Kind::Position: return "position";
    case Kind::Dolly: return "dolly";
    case Kind::Forward: return "forward";
    case Kind::Left: return "left";
    case Kind::Up: return "up";
    case Kind::Pan: return "pan";
    case Kind::Tilt: return "tilt";
    case Kind::GimbalTilt: return "gimbal_tilt";
  }
  return "unknown";
}

void validate(const Request& r) {
  if (static_cast<int>(r.kind) < 0 || static_cast<int>(r.kind) > static_cast<int>(Kind::GimbalTilt))
    fail(Status::InvalidArgument, "manipulation kind must be 0..8, got ", static_cast<int>(r.kind));
  if (r.targets.size() > 2) fail(Status::InvalidArgument, "target_count must be 0, 1 or 2, got ", r.targets.size());
  if (needs_targets(r.kind) && r.targets.empty())
    fail(Status::InvalidArgument, "the ", kind_name(r.kind), " manipulator needs at least one target");
  if (!r.targets.empty() && (r.selected < 0 || r.selected >= static_cast<int>(r.targets.size())))
    fail(Status::InvalidArgument, "selected target must be in [0, ", r.targets.size() - 1, "], got ", r.selected);
  for (const Vec3& t : r.targets) require_finite(t, "target position");
  geometry::validate(r.drone.camera);
  geometry::validate(r.drone.tilt);
  validate(Clearances{r.drone_radius, r.drone.safety_distance});
  require_pose(r.start, "start pose");
  require_pose(r.previous, "previous pose");
  if (!(std::isfinite(r.value.x()) && std::isfinite(r.value.y())))
    fail(Status::InvalidArgument, "manipulation value is not finite (", r.value.x(), ", ", r.value.y(), ")");
  for (const Vec3& t : r.targets)
    if ((r.start.position - t).norm() < 1e-9)
      fail(Status::Degenerate, "the start pose coincides with a target at (", t.x(), ", ", t.y(), ", ", t.z(), ")");
}

ViewSurface view_angle_surface(const toric::TwoTargets& t, const Vec3& p) {
  // Section coordinates (docs/toric.md): x along AB from A, y >= 0 the distance to the axis;
  // the view surfaces are symmetric about x = d/2, so x is measured from the nearer target.
  const toric::SectionFrame f = toric::section_frame(t);
  if (!geometry::finite(p)) fail(Status::InvalidArgument, "position is not finite");
  const double d = f.separation, ds = t.d_s;
  const Vec3 v = p - f.origin;
  const double x_ab = v.dot(f.u);
  const double x = std::min(x_ab, d - x_ab), y = (v - x_ab * f.u).norm();
  const double r_plane = d / 2 + ds;  // toric radius whose own replacements are planes
  if (y > 0) {
    // Toric arc of the leaf: the circle through A, B and P (centre (d/2, h), radius r) when P
    // is on its quarter from the apex down to its point farthest from M along the axis
    // (y >= h), where the leaf's plane cap begins.
    const double h = (x * x - d * x + y * y) / (2 * y);
    const double r = std::hypot(d / 2, h);
    if (r > r_plane && y >= h) {
      const double rho2 = (x - d / 2) * (x - d / 2) + y * y;
      const double alpha = std::atan2(y * d, rho2 - d * d / 4);  // the angle APB
      if (alpha >= toric::kMinAlpha) return {toric::TwoTargets{t.a, t.b, r - d / 2}, alpha, true};
    }
    // Plane cap of the leaf: the disk x = d/2 - r, y <= h(r). Below its circle's centre
    // (y < h) P is inside that leaf, hence on the cap of a smaller one; the height test is
    // implied (and skipped: at the junction rounding could fail both tests).
    const double rc = d / 2 - x;
    if (rc > r_plane) {
      const double alpha = std::asin(d / (2 * rc));
      if (alpha >= toric::kMinAlpha) return {toric::TwoTargets{t.a, t.b, -x}, alpha, true};
    }
  }
  // Inside the plain surface whose caps are planes: the plain surfaces are convex (#2) or
  // plane (#3) there and the view angle moves on them.
  const double alpha = toric::world_to_dts(t, p).alpha;
  return {t, std::clamp(alpha, toric::kMinAlpha, toric::max_alpha(t)), false};
}

Result desired_pose(const Request& r) { return desired_in(r, Vertical{}); }

bool pose_is_valid(const scene::Scene& sc, const Request& r, const DroneConfig& q) {
  if (q.roll != 0 || q.pitch != 0) return false;
  if (!(q.tilt >= r.drone.tilt.min && q.tilt <= r.drone.tilt.max)) return false;
  Clearances c{r.drone_radius, r.drone.safety_distance};
  c.margin = 0;
  return free_margin(sc, r.targets, c, q.position) >= 0 && !sc.sphere_collides(q.position, r.drone_radius);
}

Result manipulate(const scene::Scene& sc, const Request& r) {
  Result out = desired_in(r, Vertical{sc.floor_z(), sc.ceiling_z()});
  const Clearances c{r.drone_radius, r.drone.safety_distance};
  // Push/pull runs along the half-line from the manipulated target; without a target there is
  // no such line and a colliding request leaves the drone where it was.
  const Vec3 origin = r.targets.empty() ? out.pose.position : r.targets[r.selected];
  const PushPullResult pp = push_pull(sc, r.targets, c, origin, out.pose.position, r.previous.position);
  out.collision = pp.outcome;
  if (pp.outcome == PushPull::Blocked) {
    out.pose = r.previous;
    return out;
  }
  out.pose.position = pp.position;
  return out;
}

}  // namespace dronecine::manipulate
