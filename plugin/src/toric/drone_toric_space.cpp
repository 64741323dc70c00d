// Drone Toric Space conversions (paper section 4). The parametrisation, the safety surfaces
// and the camera-region intervals are derived in docs/toric.md.
#include "toric/drone_toric_space.hpp"

#include <algorithm>
#include <cmath>

#include "common/error.hpp"
#include "geometry/camera.hpp"
#include "toric/toric_surface.hpp"

namespace dronecine::toric {


namespace {

// A closed-form alpha is accepted when its surface passes this close to the point (relative
// to the distance from M); otherwise the bisection below settles it.
constexpr double kAcceptRelative = 1e-12;
constexpr int kBisectionSteps = 200;

void require_coord(const DtsCoord& c) {
  if (!(c.phi >= -1 && c.phi <= 1)) fail(Status::InvalidArgument, "phi must be in [-1, 1], got ", c.phi);
  if (!(c.theta >= -1 && c.theta <= 1)) fail(Status::InvalidArgument, "theta must be in [-1, 1], got ", c.theta);
  if (!std::isfinite(c.alpha)) fail(Status::InvalidArgument, "alpha is not finite (", c.alpha, ")");
}

double angle_between(const Vec3& a, const Vec3& b) { return std::atan2(a.cross(b).norm(), a.dot(b)); }

// Signed angle (phi, theta) from the rotation angle beta about AB and the section angle omega.
void set_phi_theta(double beta, double omega, DtsCoord& c) {
  const double abs_theta = std::clamp(omega / kPi, 0.0, 1.0);
  if (std::cos(beta) >= 0) {
    c.theta = abs_theta;
    c.phi = std::clamp(beta / (kPi / 2), -1.0, 1.0);
  } else {
    const double b = beta < 0 ? beta + 2 * kPi : beta;  // (pi/2, 3pi/2)
    c.theta = -abs_theta;
    c.phi = std::clamp((kPi - b) / (kPi / 2), -1.0, 1.0);
  }
}

// Alpha of the replacement arc through a section point (x, y) measured from the nearer target
// (x_near along the axis away from the other one): its curvature kappa_p fixes r, hence alpha.
double replacement_alpha(double x_near, double y, double d, double ds) {
  const double px = x_near + ds;
  const double den = px * px + y * y;
  if (!(den > 0)) return -1;
  const double kappa = 2 * px / den;
  const double r = (d + 2 * ds - kappa * ds * (d + ds)) / 2;
  if (!(r >= d / 2)) return -1;
  return std::asin(std::min(1.0, d / (2 * r)));
}

double radius_at(const TwoTargets& t, double alpha, double omega) { return TwoTargetSurface(t, alpha).radius_at(omega); }

// The unique alpha whose surface crosses the ray from M at omega at distance rho (surfaces are
// nested: radius_at strictly decreases with alpha). Outside the family: the nearest end.
double solve_alpha(const TwoTargets& t, const Vec3& p, double omega, double rho, double x, double y, double d) {
  const double hi = max_alpha(d, t.d_s);
  const double candidates[2] = {angle_between(t.a - p, t.b - p),
                                omega >= kPi / 2 ? replacement_alpha(x, y, d, t.d_s) : replacement_alpha(d - x, y, d, t.d_s)};
  double best = -1, best_err = INFINITY;
  for (double a : candidates) {
    if (!(a >= kMinAlpha && a <= hi)) continue;
    const double err = std::abs(radius_at(t, a, omega) - rho);
    if (err < best_err) best = a, best_err = err;
  }
  if (best_err <= kAcceptRelative * std::max(1.0, rho)) return best;
  if (rho >= radius_at(t, kMinAlpha, omega)) return kMinAlpha;
  if (rho <= radius_at(t, hi, omega)) return hi;
  double lo = kMinAlpha, up = hi;
  for (int i = 0; i < kBisectionSteps && up - lo > 1e-17; ++i) {
    const double mid = 0.5 * (lo + up);
    (radius_at(t, mid, omega) > rho ? lo : up) = mid;
  }
  return 0.5 * (lo + up);
}

Vec3 facing_direction(double yaw) { return {-std::sin(yaw), std::cos(yaw), 0}; }

void require_one_target(const OneTarget& t) {
  if (!geometry::finite(t.position)) fail(Status::InvalidArgument, "target position is not finite");
  if (!std::isfinite(t.yaw)) fail(Status::InvalidArgument, "target yaw is not finite (", t.yaw, ")");
  if (!(t.d_s > 0 && std::isfinite(t.d_s)))
    fail(Status::InvalidArgument, "safety distance d_s must be > 0 metres, got ", t.d_s);
}

}  // namespace

Vec3 dts_to_world(const TwoTargets& t, const DtsCoord& c) {
  require_coord(c);
  return TwoTargetSurface(t, c.alpha).point(c.phi, c.theta);
}

DtsCoord world_to_dts(const TwoTargets& t, const Vec3& p) {
  const SectionFrame f = section_frame(t);
  if (!geometry::finite(p)) fail(Status::InvalidArgument, "position is not finite");
  const Vec3 v = p - f.origin;
  const double d = f.separation;
  const double x = v.dot(f.u);
  const Vec3 w = v - x * f.u;
  const double y = w.norm();
  const double beta = y > 0 ? std::atan2(w.dot(f.e2), w.dot(f.e1)) : 0.0;
  const double omega = std::atan2(y, x - d / 2);
  DtsCoord c;
  set_phi_theta(beta, omega, c);
  c.alpha = solve_alpha(t, p, omega, std::hypot(x - d / 2, y), x, y, d);
  return c;
}

Vec3 dts_to_world(const OneTarget& t, const DtsCoord& c) {
  require_one_target(t);
  require_coord(c);
  if (c.alpha < t.d_s * (1 - 1e-12))
    fail(Status::InvalidArgument, "one-target alpha (sphere radius) must be >= d_s = ", t.d_s, " m, got ", c.alpha);
  const double elevation = c.phi * kPi / 2;
  const Vec3 h = facing_direction(t.yaw + c.theta * kPi);
  return t.position + c.alpha * (std::cos(elevation) * h + std::sin(elevation) * Vec3::UnitZ());
}

DtsCoord world_to_dts(const OneTarget& t, const Vec3& p) {
  require_one_target(t);
  if (!geometry::finite(p)) fail(Status::InvalidArgument, "position is not finite");
  const Vec3 v = p - t.position;
  const double horizontal = std::hypot(v.x(), v.y());
  DtsCoord c;
  c.alpha = std::max(v.norm(), t.d_s);
  c.phi = std::clamp(std::atan2(v.z(), horizontal) / (kPi / 2), -1.0, 1.0);
  if (horizontal > 0) {
    double sigma = std::remainder(std::atan2(-v.x(), v.y()) - t.yaw, 2 * kPi);
    c.theta = std::clamp(sigma / kPi, -1.0, 1.0);
  }
  return c;
}

double alpha_from_screen(const Vec2& screen_a, const Vec2& screen_b, double fov_h, double aspect) {
  if (!(std::isfinite(screen_a.x()) && std::isfinite(screen_a.y())))
    fail(Status::InvalidArgument, "screen position of A is not finite");
  if (!(std::isfinite(screen_b.x()) && std::isfinite(screen_b.y())))
    fail(Status::InvalidArgument, "screen position of B is not finite");
  geometry::CameraModel cam;
  cam.fov_h = fov_h;
  cam.aspect = aspect;
  geometry::validate(cam);
  return angle_between(geometry::view_ray_camera_frame(cam, screen_a), geometry::view_ray_camera_frame(cam, screen_b));
}

// Regions on |theta| (docs/toric.md): five intervals whose widths on the signed theta axis are
// all 0.25 -- external B is [-0.125, 0.125], external A wraps around +-1.
Vec2 region_interval(Region r) {
  switch (r) {
    case Region::ExternalB: return {0.0, 0.125};
    case Region::ExternalApexB: return {0.125, 0.375};
    case Region::Apex: return {0.375, 0.625};
    case Region::ExternalApexA: return {0.625, 0.875};
    case Region::ExternalA: return {0.875, 1.0};
  }
  fail(Status::InvalidArgument, "unknown region ", static_cast<int>(r));
}

Region region_of(double theta) {
  if (!(theta >= -1 && theta <= 1)) fail(Status::InvalidArgument, "theta must be in [-1, 1], got ", theta);
  const double a = std::abs(theta);
  if (a < 0.125) return Region::ExternalB;
  if (a < 0.375) return Region::ExternalApexB;
  if (a <= 0.625) return Region::Apex;
  if (a <= 0.875) return Region::ExternalApexA;
  return Region::ExternalA;
}

std::pair<SafetyType, SafetyType> safety_types(const TwoTargets& t, double alpha) {
  const SafetyType s = TwoTargetSurface(t, alpha).safety_type();
  return {s, s};
}

}  // namespace dronecine::toric
