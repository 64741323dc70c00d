#pragma once
// The linear system of section 6.3 for fixed segment durations: a piecewise quintic through
// key points k_0..k_n, C4 at every joint, zero velocity and acceleration at both ends.
//
// Each segment is the quintic Hermite interpolant of the position, velocity and acceleration
// at its two joints, so C0..C2 hold by construction; the unknowns are (v_j, a_j) at the n-1
// interior joints, fixed by C3 and C4 there (2(n-1) equations). The solution is linear in the
// key points and the same for the three axes: D = S k. The jerk integral is then a quadratic
// form k^T Q k per axis, which is what the portal optimisation minimises.
#include <Eigen/Core>
#include <vector>

#include "trajectory/piecewise_quintic.hpp"

namespace dronecine::trajectory {

using KeyMatrix = Eigen::Matrix<double, Eigen::Dynamic, 3>;  // row j = key point j

class C4System {
 public:
  // durations.size() >= 1, each > 0. The energy form costs O(n^3); interpolation alone
  // (re-timing) skips it.
  enum class Energy { Compute, Skip };
  explicit C4System(std::vector<double> durations, Energy energy = Energy::Compute);

  int segment_count() const { return static_cast<int>(durations_.size()); }
  const std::vector<double>& durations() const { return durations_; }
  // (2(n-1)) x (n+1): rows 2(j-1), 2(j-1)+1 give v_j, a_j of interior joint j.
  const Eigen::MatrixXd& joint_map() const { return S_; }
  // (n+1) x (n+1), symmetric positive semi-definite: sum over axes of k_a^T Q k_a is the
  // integral of the squared jerk. Empty when built with Energy::Skip.
  const Eigen::MatrixXd& energy() const { return Q_; }

  // The C4 curve through the key points ((n+1) x 3).
  PiecewiseQuintic interpolate(const KeyMatrix& keys) const;
  double jerk_integral(const KeyMatrix& keys) const;

 private:
  std::vector<double> durations_;
  Eigen::MatrixXd S_;
  Eigen::MatrixXd Q_;
};

// Coefficient map of the quintic Hermite segment: c = C(T) y, y = (p0, v0, a0, p1, v1, a1).
Eigen::Matrix<double, 6, 6> hermite_coefficients(double T);
// Squared-jerk quadratic form W on the coefficients c of one segment of duration T.
Eigen::Matrix<double, 6, 6> jerk_energy(double T);

}  // namespace dronecine::trajectory
