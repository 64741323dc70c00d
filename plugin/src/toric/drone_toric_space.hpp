#pragma once
// Drone Toric Space (paper section 4; Lino & Christie 2015 for the Toric Space it extends).
// This header is the contract other modules (plan, manipulate, coordinate) code against;
// the implementation lives beside it. Two targets A, B: a Drone Toric surface is the set of
// camera positions seeing A and B under the angle alpha, with the parts closer than d_S to a
// target replaced by a tangent surface of revolution about (AB) (types #1 concave sphere,
// #2 convex sphere, #3 plane). One target: a sphere of radius alpha >= d_S.
#include <optional>

#include "geometry/types.hpp"

namespace dronecine::toric {

using geometry::Vec2;
using geometry::Vec3;

// (alpha, phi, theta): alpha in radians (two targets) or metres (one target: sphere radius);
// phi, theta in [-1, 1] (see the paper: theta = 0 behind B, +-1 behind A, sign = side of the
// line of interest; phi = 0 at the targets' height, +1 above, -1 below).
struct DtsCoord {
  double alpha = 0, phi = 0, theta = 0;
};

enum class SafetyType : int { None = 0, Concave = 1, Convex = 2, Plane = 3 };

// Camera regions of section 4: intervals of width 0.25 on |theta| (documented in the .cpp).
enum class Region : int { ExternalA = 0, ExternalApexA = 1, Apex = 2, ExternalApexB = 3, ExternalB = 4 };

struct TwoTargets {
  Vec3 a, b;       // target positions (the points framed, e.g. heads), world frame
  double d_s = 1;  // safety distance to each target, metres
};

struct OneTarget {
  Vec3 position;
  double yaw = 0;  // facing direction (same convention as the camera yaw: 0 faces +Y)
  double d_s = 1;
};

// World position of a DTS coordinate. Throws Error(Degenerate) for coincident targets and
// Error(InvalidArgument) for out-of-range or non-finite coordinates; never returns NaN.
Vec3 dts_to_world(const TwoTargets& t, const DtsCoord& c);
// DTS coordinate of a world position (inverse of dts_to_world for every position it can return).
DtsCoord world_to_dts(const TwoTargets& t, const Vec3& p);

Vec3 dts_to_world(const OneTarget& t, const DtsCoord& c);
DtsCoord world_to_dts(const OneTarget& t, const Vec3& p);

// alpha from two desired screen positions (normalised [-1,1]^2) and the camera's horizontal
// FOV and aspect ratio: the angle between the two view rays.
double alpha_from_screen(const Vec2& screen_a, const Vec2& screen_b, double fov_h, double aspect);

Region region_of(double theta);
// The [lo, hi] interval of |theta| that a region covers.
Vec2 region_interval(Region r);

// Safety-surface types used near A and near B on the surface of angle alpha.
std::pair<SafetyType, SafetyType> safety_types(const TwoTargets& t, double alpha);

// The two-target conversions with the frame of A, B (axis, horizontal reference, separation,
// max_alpha) prepared once, for callers converting many positions against the same targets
// (the framing planner's tau-space). world_to_dts / dts_to_world delegate to it, so results
// are identical. to_dts solves alpha in closed form (the toric angle APB, or the curvature of
// the replacement arc through the point) after deciding which part of the surface the point
// is on; only points on no surface or within rounding of a junction take the slow solve
// (docs/toric.md, "world -> DTS").
class DtsFrame {
 public:
  // Validates t: Error(InvalidArgument) for non-finite targets or d_s <= 0, Error(Degenerate)
  // for coincident targets.
  explicit DtsFrame(const TwoTargets& t);
  DtsCoord to_dts(const Vec3& p) const;        // throws InvalidArgument for a non-finite p
  Vec3 to_world(const DtsCoord& c) const;      // same contract as dts_to_world
  const TwoTargets& targets() const { return t_; }
  double separation() const { return d_; }
  double max_alpha() const { return hi_; }

 private:
  double solve_alpha_slow(const Vec3& p, double omega, double rho, double x, double y) const;

  TwoTargets t_;
  Vec3 u_, e1_, e2_;  // section frame (origin t_.a), as toric::section_frame
  double d_ = 0, hi_ = 0;
};

}  // namespace dronecine::toric
