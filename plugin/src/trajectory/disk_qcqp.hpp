#pragma once
// A primal-dual interior-point method (Mehrotra predictor-corrector) for the convex problem
//   minimise 1/2 x^T P x + q^T x   subject to   x_u^2 + x_w^2 <= r^2 for each disk (u, u + 1)
// with P sparse, symmetric positive definite. It is what Ipopt does on this problem, minus
// what Ipopt needs to be general: the Newton system, once the slacks and multipliers are
// eliminated, is P plus a 2x2 block per disk, so it keeps P's band (the jerk problem's) and is
// positive definite: one band Cholesky per iteration, O(n b^2), and the corrector reuses the
// factor. Ipopt stays the reference
// (SmoothSolver::Ipopt), and a test holds the two optima together.
#include <Eigen/SparseCore>
#include <vector>

namespace dronecine::trajectory {

struct DiskQcqp {
  Eigen::SparseMatrix<double> P;  // both triangles; banded in the variables' order for speed
  Eigen::VectorXd q;
  std::vector<int> var;           // disk d constrains x(var[d]), x(var[d] + 1)
  std::vector<double> radius;
};

struct DiskQcqpResult {
  enum class Status { Converged, IterationLimit, Failed } status = Status::Failed;
  Eigen::VectorXd x;
  int iterations = 0;
};

// x0 need not be feasible. tolerance: on the dual residual (relative to |q| + 1) and the mean
// complementarity, as Ipopt's `tol`; constraints are met to feasibility_tolerance (r^2 units).
DiskQcqpResult solve_disk_qcqp(const DiskQcqp& problem, const Eigen::VectorXd& x0, int max_iterations,
                               double tolerance, double feasibility_tolerance);

}  // namespace dronecine::trajectory
