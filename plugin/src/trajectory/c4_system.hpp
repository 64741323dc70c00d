#pragma once
// The linear system of section 6.3 for fixed segment durations: a piecewise quintic through
// key points k_0..k_n, C4 at every joint, zero velocity and acceleration at both ends -- or,
// for a curve taken up by a drone already flying, a given velocity and acceleration at the
// start (StartState::Given), which enter the system as two more fixed inputs.
//
// Each segment is the quintic Hermite interpolant of the position, velocity and acceleration
// at its two joints, so C0..C2 hold by construction; the unknowns are (v_j, a_j) at the n-1
// interior joints, fixed by C3 and C4 there (2(n-1) equations). The solution is linear in the
// key points and the same for the three axes: D = S k. The jerk integral is then a quadratic
// form k^T Q k per axis, which is what the portal optimisation minimises.
#include <Eigen/Core>
#include <Eigen/OrderingMethods>
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>
#include <memory>
#include <vector>

#include "trajectory/piecewise_quintic.hpp"

namespace dronecine::trajectory {

using KeyMatrix = Eigen::Matrix<double, Eigen::Dynamic, 3>;  // row j = key point j

// Inputs are the key points (rows 0..n); with StartState::Given, row n+1 is the start
// velocity and row n+2 the start acceleration.
enum class StartState { AtRest, Given };
KeyMatrix with_start_state(const KeyMatrix& keys, const Vec3& velocity, const Vec3& acceleration);

class C4System {
 public:
  // durations.size() >= 1, each > 0. The energy form costs O(n^2) memory and O(n^3) time;
  // interpolation alone (smoothing, re-timing) skips it and costs O(n).
  enum class Energy { Compute, Skip };
  explicit C4System(std::vector<double> durations, Energy energy = Energy::Compute,
                    StartState start = StartState::AtRest);

  int segment_count() const { return static_cast<int>(durations_.size()); }
  StartState start_state() const { return start_; }
  // Rows of the input matrix: n + 1 key points, plus 2 with a given start state.
  int input_count() const { return segment_count() + (start_ == StartState::Given ? 3 : 1); }
  const std::vector<double>& durations() const { return durations_; }
  // input_count() squared, symmetric positive semi-definite: sum over axes of k_a^T Q k_a is
  // the integral of the squared jerk. Empty when built with Energy::Skip.
  const Eigen::MatrixXd& energy() const { return Q_; }

  // The C4 curve through the inputs (input_count() x 3).
  PiecewiseQuintic interpolate(const KeyMatrix& keys) const;
  double jerk_integral(const KeyMatrix& keys) const;

 private:
  std::vector<double> durations_;
  StartState start_ = StartState::AtRest;
  using Lu = Eigen::SparseLU<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>>;
  // M D + B k = 0 for the joint unknowns D; the factor is shared by copies (it is immutable).
  std::shared_ptr<const Lu> lu_;
  Eigen::SparseMatrix<double> B_;
  Eigen::MatrixXd Q_;
};

// Coefficient map of the quintic Hermite segment: c = C(T) y, y = (p0, v0, a0, p1, v1, a1).
Eigen::Matrix<double, 6, 6> hermite_coefficients(double T);
// Squared-jerk quadratic form W on the coefficients c of one segment of duration T.
Eigen::Matrix<double, 6, 6> jerk_energy(double T);

}  // namespace dronecine::trajectory
