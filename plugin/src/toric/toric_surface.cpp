#include "toric/toric_surface.hpp"

#include <algorithm>
#include <cmath>

#include "common/error.hpp"

namespace dronecine::toric {

namespace {

// |u x Z| below which AB counts as vertical and the horizontal reference falls back to Y.
constexpr double kVerticalSin = 1e-9;
// alpha may exceed max_alpha by this relative amount (rounding in world_to_dts) and be clamped.
constexpr double kAlphaSlack = 1e-12;
// |2r - d - 2 d_S| / (d + 2 d_S) below which a replacement is reported as a plane (type #3).
constexpr double kPlaneTolerance = 1e-12;

void require_unit_range(double v, const char* name) {
  if (!(v >= -1.0 && v <= 1.0)) fail(Status::InvalidArgument, name, " must be in [-1, 1], got ", v);
}

}  // namespace

double max_alpha(double separation, double d_s) { return 2 * std::atan(separation / (separation + 2 * d_s)); }
double max_alpha(const TwoTargets& t) { return max_alpha(section_frame(t).separation, t.d_s); }
double plane_alpha(double separation, double d_s) { return std::asin(separation / (separation + 2 * d_s)); }

SectionFrame section_frame(const TwoTargets& t) {
  if (!geometry::finite(t.a)) fail(Status::InvalidArgument, "target A is not finite");
  if (!geometry::finite(t.b)) fail(Status::InvalidArgument, "target B is not finite");
  if (!(t.d_s > 0 && std::isfinite(t.d_s)))
    fail(Status::InvalidArgument, "safety distance d_s must be > 0 metres, got ", t.d_s);
  SectionFrame f;
  f.origin = t.a;
  const Vec3 ab = t.b - t.a;
  f.separation = ab.norm();
  if (!(f.separation >= kMinSeparation))
    fail(Status::Degenerate, "targets A and B are ", f.separation, " m apart (coincident; need >= ", kMinSeparation, " m)");
  f.u = ab / f.separation;
  Vec3 side = f.u.cross(Vec3::UnitZ());
  if (side.norm() < kVerticalSin) side = f.u.cross(Vec3::UnitY());
  f.e1 = side.normalized();
  f.e2 = f.e1.cross(f.u);
  return f;
}

double beta_of(double phi, double theta) {
  const double b = phi * kPi / 2;
  return theta >= 0 ? b : kPi - b;
}

TwoTargetSurface::TwoTargetSurface(const TwoTargets& t, double alpha) : TwoTargetSurface(section_frame(t), t.d_s, alpha) {}

TwoTargetSurface::TwoTargetSurface(const SectionFrame& f, double d_s, double alpha) : frame_(f) {
  d_ = frame_.separation;
  ds_ = d_s;
  const double hi = max_alpha(d_, ds_);
  if (!std::isfinite(alpha) || alpha < kMinAlpha || alpha > hi * (1 + kAlphaSlack))
    fail(Status::InvalidArgument, "alpha must be in [", kMinAlpha, ", ", hi, "] radians for targets ", d_,
         " m apart with d_s = ", ds_, " m, got ", alpha);
  alpha_ = std::min(alpha, hi);
  r_ = d_ / (2 * std::sin(alpha_));
  h_ = r_ * std::cos(alpha_);
  kappa_ = (d_ + 2 * ds_ - 2 * r_) / (ds_ * (d_ + ds_));
  // Junction T_A: on the line through the two centres, O + r (O - C) / (s - r) with s = 1/kappa,
  // written with kappa so that the plane case (kappa = 0) needs no special branch.
  const double p = d_ / 2 + ds_;
  const double k = 1 - kappa_ * r_;
  const Vec2 ta(d_ / 2 + r_ * (kappa_ * p - 1) / k, h_ / k);
  omega_a_ = std::clamp(std::atan2(ta.y(), ta.x() - d_ / 2), kPi / 2, kPi);
}

SafetyType TwoTargetSurface::safety_type() const {
  const double excess = 2 * r_ - d_ - 2 * ds_;
  if (std::abs(excess) <= kPlaneTolerance * (d_ + 2 * ds_)) return SafetyType::Plane;
  return excess > 0 ? SafetyType::Concave : SafetyType::Convex;
}

bool TwoTargetSurface::on_toric_part(double theta) const {
  const double w = std::abs(theta) * kPi;
  return w >= kPi - omega_a_ && w <= omega_a_;
}

double TwoTargetSurface::replacement_radius(double w) const {
  // Ray M + R (cos w, sin w) against kappa |X - L|^2 = 2 (X - L)_x, L = (-d_S, 0); the near root
  // in the cancellation-free form (see docs/toric.md).
  const double p = d_ / 2 + ds_;
  const double b = std::cos(w) * (kappa_ * p - 1);
  const double c = p * (kappa_ * p - 2);
  const double disc = std::max(0.0, b * b - kappa_ * c);
  const double den = -b - std::sqrt(disc);
  return den < 0 ? c / den : p;  // den = 0 only on the axis side limit, where R -> p
}

double TwoTargetSurface::radius_at(double omega) const {
  if (omega >= kPi - omega_a_ && omega <= omega_a_) {
    const double hs = h_ * std::sin(omega);
    return hs + std::sqrt(hs * hs + d_ * d_ / 4);
  }
  return replacement_radius(std::max(omega, kPi - omega));
}

Vec2 TwoTargetSurface::section_point(double omega) const {
  const double R = radius_at(omega);
  return {d_ / 2 + R * std::cos(omega), R * std::sin(omega)};
}

Vec2 TwoTargetSurface::gradient_at(double omega, const Vec2& x) const {
  if (omega >= kPi - omega_a_ && omega <= omega_a_) return x - toric_centre();
  if (omega > kPi / 2) return kappa_ * (x - Vec2(-ds_, 0)) - Vec2(1, 0);
  return kappa_ * (x - Vec2(d_ + ds_, 0)) + Vec2(1, 0);  // mirror of A's about x = d/2
}

Vec2 TwoTargetSurface::section_tangent(double omega) const {
  const Vec2 e(std::cos(omega), std::sin(omega)), e_perp(-std::sin(omega), std::cos(omega));
  const double R = radius_at(omega);
  const Vec2 x = section_point(omega);
  const Vec2 g = gradient_at(omega, x);
  const double ge = g.dot(e);
  // Star-shapedness about M keeps g.e away from 0; the guard only protects against rounding.
  const double dR = std::abs(ge) > 1e-300 ? -R * g.dot(e_perp) / ge : 0.0;
  return dR * e + R * e_perp;
}

Vec3 TwoTargetSurface::section_to_world(const Vec2& x, double beta) const {
  return frame_.origin + x.x() * frame_.u + x.y() * (std::cos(beta) * frame_.e1 + std::sin(beta) * frame_.e2);
}

Vec3 TwoTargetSurface::point(double phi, double theta) const {
  require_unit_range(phi, "phi");
  require_unit_range(theta, "theta");
  return section_to_world(section_point(std::abs(theta) * kPi), beta_of(phi, theta));
}

Vec3 TwoTargetSurface::d_dphi(double phi, double theta) const {
  require_unit_range(phi, "phi");
  require_unit_range(theta, "theta");
  const double beta = beta_of(phi, theta);
  const double dbeta = theta >= 0 ? kPi / 2 : -kPi / 2;
  const Vec2 x = section_point(std::abs(theta) * kPi);
  return x.y() * dbeta * (-std::sin(beta) * frame_.e1 + std::cos(beta) * frame_.e2);
}

Vec3 TwoTargetSurface::d_dtheta(double phi, double theta) const {
  require_unit_range(phi, "phi");
  require_unit_range(theta, "theta");
  const double beta = beta_of(phi, theta);
  const double domega = theta >= 0 ? kPi : -kPi;
  const Vec2 t = section_tangent(std::abs(theta) * kPi);
  return domega * (t.x() * frame_.u + t.y() * (std::cos(beta) * frame_.e1 + std::sin(beta) * frame_.e2));
}

TwoTargets closest_convex(const TwoTargets& t, double alpha) {
  const TwoTargetSurface s(t, alpha);
  if (s.safety_type() != SafetyType::Concave) return t;
  TwoTargets out = t;
  out.d_s = s.toric_radius() - s.separation() / 2;
  return out;
}

bool in_dts(const TwoTargets& t, const Vec3& p, double tol) {
  const Vec3 q = dts_to_world(t, world_to_dts(t, p));
  return (q - p).norm() <= tol;
}

bool in_dts(const OneTarget& t, const Vec3& p, double tol) {
  const Vec3 q = dts_to_world(t, world_to_dts(t, p));
  return (q - p).norm() <= tol;
}

}  // namespace dronecine::toric
