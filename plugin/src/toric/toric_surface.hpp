#pragma once
// One Drone Toric surface of two targets (the surface of a given alpha) and its 2-D
// cross-section. The derivation is docs/toric.md; in short, in the half-plane of section
// (abscissa x along AB from A, ordinate y >= 0 the distance to line AB):
//  - the toric arc is the circle through A=(0,0), B=(d,0) with centre O=(d/2, h),
//    r = d / (2 sin alpha), h = r cos alpha;
//  - each safety replacement is a circle centred on the axis through L_A = (-d_S, 0) (the
//    only way a surface of revolution can be tangent to the safety sphere and smooth on the
//    axis); its signed curvature kappa (> 0 convex type #2, 0 plane type #3, < 0 concave
//    type #1) follows from tangency with the toric circle:
//        kappa = (d + 2 d_S - 2 r) / (d_S (d + d_S));
//  - B's replacement is the mirror image about x = d/2.
// A section point is addressed by its polar angle omega in [0, pi] about the midpoint M of AB
// (omega = 0 behind B, pi behind A); every surface is star-shaped about M, so theta = omega / pi.
#include "toric/drone_toric_space.hpp"

namespace dronecine::toric {

using geometry::kPi;

// Targets closer than this are coincident: the surface's scale collapses.
constexpr double kMinSeparation = 1e-6;  // metres
// Smallest alpha represented: below it the surface is > 10^6 separations away.
constexpr double kMinAlpha = 1e-6;  // radians

// Largest alpha with a C1 Drone Toric surface: the two safety replacements meet at the apex
// and the surface is the sphere of radius d/2 + d_S about M (docs/toric.md).
double max_alpha(double separation, double d_s);
double max_alpha(const TwoTargets& t);
// The alpha at which both replacements are planes (type #3); type #1 below, #2 above.
double plane_alpha(double separation, double d_s);

// Orthonormal frame of the section: u along AB; e1 horizontal (u x Z, the theta > 0 side);
// e2 = e1 x u points up. When AB is within 1e-9 rad of vertical, e1 = u x Y instead.
struct SectionFrame {
  Vec3 origin, u, e1, e2;
  double separation = 0;
};
SectionFrame section_frame(const TwoTargets& t);  // validates t

class TwoTargetSurface {
 public:
  // Throws InvalidArgument unless alpha is in [kMinAlpha, max_alpha(t)].
  TwoTargetSurface(const TwoTargets& t, double alpha);
  // The same surface from an already validated frame (section_frame(t)) and d_S = t.d_s.
  TwoTargetSurface(const SectionFrame& f, double d_s, double alpha);

  double alpha() const { return alpha_; }
  double separation() const { return d_; }
  double safety_distance() const { return ds_; }
  SafetyType safety_type() const;
  double toric_radius() const { return r_; }
  Vec2 toric_centre() const { return {d_ / 2, h_}; }
  // Signed curvature of A's (and B's) replacement arc, 1/m.
  double safety_curvature() const { return kappa_; }
  // Polar angle about M of the junction T_A between the toric arc and A's replacement
  // (B's junction is at pi - junction_omega()). In [pi/2, pi].
  double junction_omega() const { return omega_a_; }
  // theta in [0, 1] of A's junction: |theta| in [1 - j, j] is the pure toric part.
  double junction_theta() const { return omega_a_ / kPi; }
  bool on_toric_part(double theta) const;

  // Section point at polar angle omega in [0, pi] about M, and its derivative d/d omega.
  Vec2 section_point(double omega) const;
  Vec2 section_tangent(double omega) const;
  double radius_at(double omega) const;  // |section_point - M|

  const SectionFrame& frame() const { return frame_; }
  Vec3 point(double phi, double theta) const;
  // Partial derivatives of point(phi, theta), metres per unit of phi / theta.
  Vec3 d_dphi(double phi, double theta) const;
  Vec3 d_dtheta(double phi, double theta) const;

 private:
  // Implicit function of the circle the point at omega lies on, and its gradient.
  Vec2 gradient_at(double omega, const Vec2& x) const;
  double replacement_radius(double omega_a_side) const;
  Vec3 section_to_world(const Vec2& x, double beta) const;

  SectionFrame frame_;
  double alpha_, d_, ds_, r_, h_, kappa_, omega_a_;
};

// Rotation angle about AB of a (phi, theta) pair: phi * pi/2 on the theta >= 0 side,
// pi - phi * pi/2 on the other side (both sides meet at phi = +-1, straight above/below AB).
double beta_of(double phi, double theta);

// The "closest convex" surface the view-angle manipulator moves on (paper section 5): if the
// surface of alpha is concave (type #1) the safety distance grows until it is a plane (type
// #3); otherwise the targets are returned unchanged.
TwoTargets closest_convex(const TwoTargets& t, double alpha);

// True if p lies on a Drone Toric surface (round trip within tol metres): not within d_S of a
// target, not inside the max_alpha sphere about M, not on the axis beyond the safety points.
bool in_dts(const TwoTargets& t, const Vec3& p, double tol = 1e-6);

// The original per-call world -> DTS solve (both closed-form alpha candidates checked on
// freshly built surfaces, then bisection): the oracle DtsFrame::to_dts is tested against.
DtsCoord reference_world_to_dts(const TwoTargets& t, const Vec3& p);
bool in_dts(const OneTarget& t, const Vec3& p, double tol = 1e-6);

}  // namespace dronecine::toric
