#pragma once
// Discrete-time LQR: zero-order-hold discretisation and the discrete algebraic Riccati
// equation P = Q + A'PA - A'PB (R + B'PB)^-1 B'PA, solved by the structure-preserving
// doubling algorithm (quadratic convergence, no eigen-decomposition of the symplectic pencil).
#include <Eigen/Core>

namespace dronecine::control {

struct DiscreteSystem {
  Eigen::MatrixXd A, B;
};
// x' = Ac x + Bc u held constant over dt: A = exp(Ac dt), B = int_0^dt exp(Ac s) ds Bc.
DiscreteSystem discretise(const Eigen::MatrixXd& Ac, const Eigen::MatrixXd& Bc, double dt);

// Stabilising solution of the DARE; Q symmetric PSD, R symmetric PD, (A, B) stabilisable.
// Throws Status::Degenerate if it does not converge.
Eigen::MatrixXd solve_dare(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                           const Eigen::MatrixXd& R);

// Gain K of u = -K x for the discrete system.
Eigen::MatrixXd lqr_gain(const DiscreteSystem& sys, const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R);

}  // namespace dronecine::control
