// Drone Toric Space conversions (paper section 4). The parametrisation, the safety surfaces
// and the camera-region intervals are derived in docs/toric.md.
#include "toric/drone_toric_space.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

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
// front is cos(beta) >= 0, the theta > 0 side.
void set_phi_theta(double beta, bool front, double omega, DtsCoord& c) {
  const double abs_theta = std::clamp(omega / kPi, 0.0, 1.0);
  if (front) {
    c.theta = abs_theta;
    c.phi = std::clamp(beta / (kPi / 2), -1.0, 1.0);
  } else {
    const double b = beta < 0 ? beta + 2 * kPi : beta;  // (pi/2, 3pi/2)
    c.theta = -abs_theta;
    c.phi = std::clamp((kPi - b) / (kPi / 2), -1.0, 1.0);
  }
}
void set_phi_theta(double beta, double omega, DtsCoord& c) { set_phi_theta(beta, std::cos(beta) >= 0, omega, c); }

// cos(beta) >= 0 for beta = atan2(w2, w1), without the cosine unless beta is within ~1e-8 rad
// of +-pi/2 (there the sign of w1 and of the rounded cos(beta) could disagree).
bool front_side(double beta, double w1, double w2) {
  return std::abs(w1) > 1e-8 * std::abs(w2) ? w1 > 0 : std::cos(beta) >= 0;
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

// The unique alpha whose surface crosses the ray from M at omega at distance rho (surfaces are
// nested: radius_at strictly decreases with alpha). Outside the family: the nearest end.
// f is section_frame(t); a surface built from it equals TwoTargetSurface(t, alpha).
double solve_alpha(const SectionFrame& f, const TwoTargets& t, const Vec3& p, double omega, double rho, double x,
                   double y) {
  const double d = f.separation;
  const auto radius_at = [&](double alpha) { return TwoTargetSurface(f, t.d_s, alpha).radius_at(omega); };
  const double hi = max_alpha(d, t.d_s);
  const double candidates[2] = {angle_between(t.a - p, t.b - p),
                                omega >= kPi / 2 ? replacement_alpha(x, y, d, t.d_s) : replacement_alpha(d - x, y, d, t.d_s)};
  double best = -1, best_err = INFINITY;
  for (double a : candidates) {
    if (!(a >= kMinAlpha && a <= hi)) continue;
    const double err = std::abs(radius_at(a) - rho);
    if (err < best_err) best = a, best_err = err;
  }
  if (best_err <= kAcceptRelative * std::max(1.0, rho)) return best;
  if (rho >= radius_at(kMinAlpha)) return kMinAlpha;
  if (rho <= radius_at(hi)) return hi;
  double lo = kMinAlpha, up = hi;
  for (int i = 0; i < kBisectionSteps && up - lo > 1e-17; ++i) {
    const double mid = 0.5 * (lo + up);
    (radius_at(mid) > rho ? lo : up) = mid;
  }
  return 0.5 * (lo + up);
}

// Curvature (2) of the safety replacement of the surface whose toric radius is r.
double replacement_curvature(double r, double d, double ds) { return (d + 2 * ds - 2 * r) / (ds * (d + ds)); }

// Which part of the surface (toric radius r, centre height h, replacement curvature kappa) the
// ray from M at omega meets, with cos omega = dx / rho: +1 the toric arc, -1 a safety
// replacement, 0 within rounding of a junction. The junction T_A is TwoTargetSurface's; the
// test |cos omega| <= -cos(junction_omega) replaces its two atan2.
int surface_part(double dx, double rho, double r, double h, double kappa, double d, double ds) {
  const double p = d / 2 + ds;
  const double k = 1 - kappa * r;
  const double jx = r * (kappa * p - 1) / k, jy = h / k;  // T_A - M
  // cos of clamp(atan2(jy, jx), pi/2, pi).
  const double cos_j = jy >= 0 && jx < 0 ? jx / std::sqrt(jx * jx + jy * jy) : 0.0;
  const double margin = -cos_j * rho - std::abs(dx);
  if (!std::isfinite(margin)) return 0;
  const double band = 1e-10 * rho;
  return margin > band ? 1 : margin < -band ? -1 : 0;
}

// TwoTargetSurface::replacement_radius for curvature kappa and |cos omega| = abs_cos, with a
// bound on its rounding error: for strongly concave dents (kappa p << -1) seen from near the
// axis the discriminant b^2 - kappa c cancels, and the radius is only good to ~1e-12 relative.
struct RadiusEstimate {
  double radius, noise;
};
RadiusEstimate replacement_radius(double kappa, double abs_cos, double p) {
  constexpr double eps = std::numeric_limits<double>::epsilon();
  const double b = -abs_cos * (kappa * p - 1);
  const double c = p * (kappa * p - 2);
  const double b2 = b * b, kc = kappa * c;
  const double disc = std::max(0.0, b2 - kc);
  const double sq = std::sqrt(disc);
  const double den = -b - sq;
  if (!(den < 0)) return {p, INFINITY};
  const double disc_noise = 2 * eps * (b2 + std::abs(kc));
  const double sq_noise = sq > 0 ? disc_noise / (2 * sq) : std::sqrt(disc_noise);
  const double radius = c / den;
  return {radius, std::abs(radius) * ((sq_noise + eps * std::abs(b)) / -den + 4 * eps)};
}

// Closed-form alpha (docs/toric.md, "world -> DTS"). The two candidates of solve_alpha, each
// checked the way solve_alpha checks it (the radius of its surface along the ray from M
// against rho), but from r and h obtained without trigonometry. A candidate is returned only
// when it passes and the other one fails, both with a margin of four times the rounding bound,
// so that solve_alpha's own checks would choose the same; anything else returns -1 for
// solve_alpha itself: points on no surface (inside the max_alpha sphere, on the axis, beyond
// kMinAlpha), within rounding of a junction, or where a check is within rounding of the
// tolerance (near the axis behind a target, where all replacements meet at L_A).
double fast_alpha(double x, double y, double omega, double rho, double d, double ds, double hi) {
  constexpr double eps = std::numeric_limits<double>::epsilon();
  const double p = d / 2 + ds;
  if (!(y > 0) || !(rho > p * (1 + 1e-9))) return -1;
  const double q = d * d / 4, dx = x - d / 2;
  const double abs_cos = std::abs(dx) / rho, sin_w = y / rho;
  const double tol = kAcceptRelative * std::max(1.0, rho);
  const auto passes = [&](double err, double noise) { return err + 4 * noise <= tol; };
  const auto fails = [&](double err, double noise) { return err - 4 * noise > tol; };
  // Toric candidate, the angle APB: in the section PA = (-x, -y), PB = (d - x, -y), so
  // |PA x PB| = y d and PA.PB = rho^2 - d^2/4; r = d / (2 sin) and h = r cos follow.
  const double cross = y * d, dot = rho * rho - q;
  const double at = std::atan2(cross, dot);
  if (!(at >= kMinAlpha * (1 + 1e-9) && at <= hi * (1 - 1e-9))) return -1;
  const double rt = std::sqrt(cross * cross + dot * dot) / (2 * y), ht = dot / (2 * y);
  const double kt = replacement_curvature(rt, d, ds);
  const int part_t = surface_part(dx, rho, rt, ht, kt, d, ds);
  if (part_t == 0) return -1;
  // On its toric part the toric circle through P passes through P: the residual is rounding.
  RadiusEstimate on_t{rho, 8 * eps * rho};
  if (part_t < 0) on_t = replacement_radius(kt, abs_cos, p);
  const double err_t = std::abs(on_t.radius - rho);
  // Replacement candidate: the circle (1) through P fixes kappa, hence r (replacement_alpha).
  const double x_near = omega >= kPi / 2 ? x : d - x;
  const double px = x_near + ds;
  const double kr = 2 * px / (px * px + y * y);
  const double rr = (d + 2 * ds - kr * ds * (d + ds)) / 2;
  const bool has_r = rr >= d / 2;  // as replacement_alpha
  RadiusEstimate on_r{INFINITY, 0};
  if (has_r) {
    const double hr = std::sqrt(std::max(0.0, rr * rr - q));
    const int part_r = surface_part(dx, rho, rr, hr, kr, d, ds);
    if (part_r == 0) return -1;
    if (part_r < 0) {
      on_r = replacement_radius(kr, abs_cos, p);
    } else {
      const double hs = hr * sin_w;
      on_r = {hs + std::sqrt(hs * hs + q), 8 * eps * rho};
    }
  }
  const double err_r = std::abs(on_r.radius - rho);
  if (passes(err_t, on_t.noise) && (!has_r || fails(err_r, on_r.noise))) return at;
  if (has_r && passes(err_r, on_r.noise) && fails(err_t, on_t.noise)) {
    const double ar = std::asin(std::min(1.0, d / (2 * rr)));
    if (ar >= kMinAlpha && ar <= hi) return ar;
  }
  return -1;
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

DtsCoord reference_world_to_dts(const TwoTargets& t, const Vec3& p) {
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
  c.alpha = solve_alpha(f, t, p, omega, std::hypot(x - d / 2, y), x, y);
  return c;
}

DtsFrame::DtsFrame(const TwoTargets& t) : t_(t) {
  const SectionFrame f = section_frame(t);
  u_ = f.u;
  e1_ = f.e1;
  e2_ = f.e2;
  d_ = f.separation;
  hi_ = toric::max_alpha(d_, t.d_s);
}

double DtsFrame::solve_alpha_slow(const Vec3& p, double omega, double rho, double x, double y) const {
  SectionFrame f;
  f.origin = t_.a;
  f.u = u_;
  f.e1 = e1_;
  f.e2 = e2_;
  f.separation = d_;
  return solve_alpha(f, t_, p, omega, rho, x, y);
}

DtsCoord DtsFrame::to_dts(const Vec3& p) const {
  if (!geometry::finite(p)) fail(Status::InvalidArgument, "position is not finite");
  // phi, theta and rho exactly as reference_world_to_dts.
  const Vec3 v = p - t_.a;
  const double d = d_;
  const double x = v.dot(u_);
  const Vec3 w = v - x * u_;
  const double y = w.norm();
  const double w1 = w.dot(e1_), w2 = w.dot(e2_);
  const double beta = y > 0 ? std::atan2(w2, w1) : 0.0;
  const double omega = std::atan2(y, x - d / 2);
  DtsCoord c;
  set_phi_theta(beta, front_side(beta, w1, w2), omega, c);
  const double rho = std::hypot(x - d / 2, y);
  const double a = fast_alpha(x, y, omega, rho, d, t_.d_s, hi_);
  c.alpha = a >= 0 ? a : solve_alpha_slow(p, omega, rho, x, y);
  return c;
}

Vec3 DtsFrame::to_world(const DtsCoord& c) const {
  require_coord(c);
  SectionFrame f;
  f.origin = t_.a;
  f.u = u_;
  f.e1 = e1_;
  f.e2 = e2_;
  f.separation = d_;
  return TwoTargetSurface(f, t_.d_s, c.alpha).point(c.phi, c.theta);
}

DtsCoord world_to_dts(const TwoTargets& t, const Vec3& p) { return DtsFrame(t).to_dts(p); }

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
