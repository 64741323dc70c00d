#include "control/lqr.hpp"

#include <Eigen/LU>
#include <unsupported/Eigen/MatrixFunctions>

#include "common/error.hpp"

namespace dronecine::control {

DiscreteSystem discretise(const Eigen::MatrixXd& Ac, const Eigen::MatrixXd& Bc, double dt) {
  const auto n = Ac.rows(), m = Bc.cols();
  // Van Loan: exp([[Ac, Bc], [0, 0]] dt) = [[A, B], [0, I]].
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n + m, n + m);
  M.topLeftCorner(n, n) = Ac * dt;
  M.topRightCorner(n, m) = Bc * dt;
  const Eigen::MatrixXd E = M.exp();
  return {E.topLeftCorner(n, n), E.topRightCorner(n, m)};
}

Eigen::MatrixXd solve_dare(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                           const Eigen::MatrixXd& R) {
  const auto n = A.rows();
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd Ak = A, Gk = B * R.partialPivLu().solve(B.transpose()), Hk = Q;
  for (int iter = 0; iter < 100; ++iter) {
    const Eigen::PartialPivLU<Eigen::MatrixXd> W(I + Gk * Hk);
    const Eigen::MatrixXd WA = W.solve(Ak), WG = W.solve(Gk);
    const Eigen::MatrixXd Hn = Hk + Ak.transpose() * Hk * WA;
    Gk = Gk + Ak * WG * Ak.transpose();
    Ak = Ak * WA;
    const double change = (Hn - Hk).norm();
    Hk = 0.5 * (Hn + Hn.transpose());
    if (!Hk.allFinite()) break;
    if (change <= 1e-13 * Hk.norm()) return Hk;
  }
  fail(Status::Degenerate, "the Riccati equation did not converge: the model is not stabilisable with these weights");
}

Eigen::MatrixXd lqr_gain(const DiscreteSystem& sys, const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R) {
  const Eigen::MatrixXd P = solve_dare(sys.A, sys.B, Q, R);
  const Eigen::MatrixXd S = R + sys.B.transpose() * P * sys.B;
  return S.partialPivLu().solve(sys.B.transpose() * P * sys.A);
}

}  // namespace dronecine::control
