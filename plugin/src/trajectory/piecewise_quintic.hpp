#pragma once
// A C4 trajectory as consecutive quintic polynomials in physical time (section 6.3). Each
// segment i is p_i(s) = sum_k c_ik s^k for s in [0, T_i]; the curve's time t runs over the
// concatenation. Metres, seconds, world frame.
#include <Eigen/Core>
#include <utility>
#include <vector>

#include "geometry/types.hpp"

namespace dronecine::trajectory {

using geometry::Vec3;
// Columns are the coefficients c_0 .. c_5 of one segment, rows the axes x, y, z.
using SegmentCoeffs = Eigen::Matrix<double, 3, 6>;

class PiecewiseQuintic {
 public:
  PiecewiseQuintic() = default;
  // durations[i] > 0 and coeffs.size() == durations.size() (checked).
  PiecewiseQuintic(std::vector<double> durations, std::vector<SegmentCoeffs> coeffs);

  bool empty() const { return coeffs_.empty(); }
  int segment_count() const { return static_cast<int>(coeffs_.size()); }
  double duration() const { return starts_.empty() ? 0.0 : starts_.back(); }
  const std::vector<double>& segment_durations() const { return durations_; }
  // Time at which segment i starts; segment_start(segment_count()) == duration().
  double segment_start(int i) const { return starts_[static_cast<size_t>(i)]; }
  const SegmentCoeffs& coefficients(int i) const { return coeffs_[static_cast<size_t>(i)]; }

  // Derivative of the given order (0 = position .. 5) at time t, clamped to [0, duration()].
  Vec3 evaluate(double t, int order = 0) const;
  // Same on segment i at local time s in [0, T_i] (not clamped: joints are checked this way).
  Vec3 segment_evaluate(int i, double s, int order) const;
  // Segment index and local time of curve time t (clamped).
  std::pair<int, double> locate(double t) const;
  // Position at joint j (0 .. segment_count()).
  Vec3 joint(int j) const;
  // Integral of the squared jerk over the whole curve (the objective of section 6.3).
  double jerk_integral() const;

 private:
  std::vector<double> durations_;
  std::vector<double> starts_;
  std::vector<SegmentCoeffs> coeffs_;
};

// Row vector r such that r . c is the order-th derivative at local time s of a quintic with
// coefficients c.
Eigen::Matrix<double, 1, 6> derivative_row(double s, int order);

}  // namespace dronecine::trajectory
