#pragma once
// Section 6.3's portal problem written over the joints, so that its Hessian is banded.
//
// The C4 spline through fixed key points is the curve that minimises the jerk integral over
// all C2 piecewise quintics through them (the first variation of the integral vanishes for
// every interior velocity and acceleration exactly when the third and fourth derivatives are
// continuous there). So instead of eliminating the joint velocities and accelerations through
// the dense C4 solve, they stay variables next to the free key point coordinates: the jerk
// integral is then a sum of per-segment quadratics in the variables of two neighbouring
// joints, a block-tridiagonal quadratic form, and the optimum is the same C4 curve.
//
// Variables, joint by joint for the interior joints j = 1..n-1: v_j (3) scaled by the mean
// duration T_j around the joint, a_j (3) scaled by T_j^2 (so all are in metres and of
// comparable size), then, if the joint's portal is free, its coordinates (u, w) in the portal
// plane: k_j = c_j + u e1_j + w e2_j.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <vector>

#include "trajectory/c4_system.hpp"

namespace dronecine::trajectory {

struct PortalDisk {
  int joint;  // key point index
  Vec3 centre, e1, e2;
  double radius;
  int var;  // index of u in the variable vector; w is var + 1
};

// J(x) = x^T A x + 2 b^T x + c, the jerk integral of the piecewise quintic the variables give.
struct JerkProblem {
  int n = 0;  // segments
  std::vector<double> durations;
  std::vector<PortalDisk> disks;
  std::vector<int> joint_var;  // first variable of interior joint j (index j); -1 for the ends
  std::vector<double> joint_scale;
  Eigen::SparseMatrix<double> A;  // symmetric, both triangles stored
  Eigen::VectorXd b;
  double c = 0;

  int size() const { return static_cast<int>(b.size()); }
  double objective(const Eigen::VectorXd& x) const { return x.dot(A * x) + 2 * b.dot(x) + c; }
  // The key points x puts the free joints at; the others are `inputs`' rows.
  KeyMatrix keys(const KeyMatrix& inputs, const Eigen::VectorXd& x) const;
  // Variables for a C4 curve through `inputs` (the joint derivatives read off the curve).
  Eigen::VectorXd variables(const PiecewiseQuintic& curve, const KeyMatrix& inputs) const;
};

// inputs: C4System's inputs (key points, then the start velocity and acceleration if given).
// disks: the free portals (joint, centre, plane basis, radius; var is filled in here).
JerkProblem build_jerk_problem(const KeyMatrix& inputs, const std::vector<double>& durations, StartState start,
                               std::vector<PortalDisk> disks);

}  // namespace dronecine::trajectory
