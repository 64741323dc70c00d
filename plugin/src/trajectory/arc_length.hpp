#pragma once
// Arc-length reparametrisation S(u), u in [0, L] (section 6.4).
#include <vector>

#include "trajectory/piecewise_quintic.hpp"

namespace dronecine::trajectory {

class ArcLength {
 public:
  // Tabulates the curve with kSubdivisions intervals per segment, each integrated by 5-point
  // Gauss-Legendre (error far below a millimetre for drone-sized curves).
  explicit ArcLength(const PiecewiseQuintic& curve);

  double length() const { return s_.back(); }
  // Arc length from the start to curve time t (clamped).
  double length_at(double t) const;
  // Curve time at arc length u (clamped to [0, L]).
  double time_at(double u) const;
  Vec3 point(double u) const { return curve_->evaluate(time_at(u)); }
  // Unit tangent dS/du and curvature vector d2S/du2 at u; finite everywhere, including the
  // rest points at the ends where the time parametrisation has zero speed.
  Vec3 tangent(double u) const;
  Vec3 curvature(double u) const;
  const PiecewiseQuintic& curve() const { return *curve_; }
  // The table: curve times and the arc length at each, kSubdivisions intervals per segment
  // (interval k lies in segment k / kSubdivisions).
  const std::vector<double>& table_times() const { return t_; }
  const std::vector<double>& table_lengths() const { return s_; }

  static constexpr int kSubdivisions = 16;

 private:
  double integrate(double t0, double t1) const;
  const PiecewiseQuintic* curve_;
  std::vector<double> t_, s_;
};

}  // namespace dronecine::trajectory
