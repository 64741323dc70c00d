#pragma once
// Section 6.3: the C4 piecewise quintic through the planner's key points, with each interior
// key point free inside its portal disk so as to minimise the integral of the squared jerk.
//
// Each free key point is k_i = c_i + u_i e1_i + w_i e2_i, (e1, e2) an orthonormal basis of the
// portal plane, which makes "in the portal plane" exact by construction; the disk is the
// inequality u_i^2 + w_i^2 <= r_i^2. The joints' velocities and accelerations are variables
// too (jerk_problem.hpp): the objective is then a banded quadratic whose minimum over them is
// the C4 spline, so the solver's Newton systems are banded and the cost grows linearly with
// the segments. The returned curve is re-solved as the exact C4 spline through the optimised
// key points. Gradient, Jacobian and Hessian are exact.
#include <string>
#include <vector>

#include "trajectory/feasibility.hpp"

namespace dronecine::trajectory {

struct Portal {
  Vec3 centre = Vec3::Zero();
  Vec3 normal = Vec3::UnitX();  // need not be unit; must be non-zero
  double radius = 0;            // metres, >= 0; 0 pins the key point to the centre
};

enum class SmoothStatus {
  Optimal = 0,       // the solver converged
  Approximate = 1,   // iteration limit or "acceptable" stop: the best feasible iterate is returned
  SolverFailed = 2,  // the solver failed: the curve through the planner's key points is returned
  NotOptimised = 3,  // nothing to optimise (no free key point, or optimisation switched off)
};
const char* to_string(SmoothStatus s);

// Both solve the same banded problem (jerk_problem.hpp) to the same optimum; the interior
// point is the default because Ipopt's per-iteration bookkeeping dominates on these sizes.
enum class SmoothSolver {
  InteriorPoint = 0,  // disk_qcqp.hpp: a band Cholesky per iteration
  Ipopt = 1,          // the reference (MUMPS on the same sparse KKT system)
};

struct SmoothSettings {
  DynamicLimits limits;
  TimeAllocation times;
  // The curve's velocity and acceleration at its start (world frame). Zero: it starts at rest,
  // as in the paper. A drone replanning in flight passes its own, so the new curve leaves the
  // way it is flying (|velocity| <= max_speed, |acceleration| <= max_acceleration).
  Vec3 start_velocity = Vec3::Zero();
  Vec3 start_acceleration = Vec3::Zero();
  bool optimise = true;
  SmoothSolver solver = SmoothSolver::InteriorPoint;
  int max_iterations = 100;  // solver iterations; the QCQP typically converges in 10-25
  double tolerance = 1e-6;   // relative convergence tolerance (Ipopt's `tol`); the objective is scaled to O(1)
};

struct SmoothResult {
  PiecewiseQuintic curve;   // final, after re-timing
  KeyMatrix keys;           // key points the curve passes through, (n+1) x 3
  SmoothStatus status = SmoothStatus::NotOptimised;
  std::string solver_message;        // the solver's return status when it ran (Ipopt's status name)
  int iterations = 0;
  std::vector<double> allocated_times;  // durations before re-timing
  double jerk_interpolating = 0;     // jerk integral through the planner's points, allocated times
  double jerk_optimised = 0;         // same with the optimised points (<= jerk_interpolating)
  bool retimed = false;              // some segments were slowed to respect the limits
  double slowdown = 1.0;             // final duration / allocated duration
  SegmentPeaks peak;                 // sampled peak speed and acceleration of `curve`
};

// keys: >= 2 points. portals: empty (no freedom) or one per key point; the first and last are
// ignored (the ends are fixed). An interior key point must lie in its portal disk.
SmoothResult smooth(const std::vector<Vec3>& keys, const std::vector<Portal>& portals, const SmoothSettings& settings);

// Checks settings and inputs, naming the bad one (also used by the C ABI before smoothing).
void validate(const std::vector<Vec3>& keys, const std::vector<Portal>& portals, const SmoothSettings& settings);

// Tolerance for "inside the portal": relative to the portal's scale, as the planner's floats.
double portal_tolerance(const Portal& p);

}  // namespace dronecine::trajectory
