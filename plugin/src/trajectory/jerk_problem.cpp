#include "trajectory/jerk_problem.hpp"

#include <Eigen/SparseCore>
#include <algorithm>

namespace dronecine::trajectory {

namespace {

constexpr int kJointDerivatives = 6;  // v and a, three axes each

int variable_count(bool free) { return kJointDerivatives + (free ? 2 : 0); }

}  // namespace

KeyMatrix JerkProblem::keys(const KeyMatrix& inputs, const Eigen::VectorXd& x) const {
  KeyMatrix K = inputs;
  for (const auto& d : disks) K.row(d.joint) = (d.centre + x(d.var) * d.e1 + x(d.var + 1) * d.e2).transpose();
  return K;
}

Eigen::VectorXd JerkProblem::variables(const PiecewiseQuintic& curve, const KeyMatrix& inputs) const {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(size());
  for (int j = 1; j < n; ++j) {
    const int v = joint_var[static_cast<size_t>(j)];
    const double T = joint_scale[static_cast<size_t>(j)];
    x.segment<3>(v) = T * curve.segment_evaluate(j, 0, 1);
    x.segment<3>(v + 3) = T * T * curve.segment_evaluate(j, 0, 2);
  }
  for (const auto& d : disks) {
    const Vec3 off = inputs.row(d.joint).transpose() - d.centre;
    x(d.var) = off.dot(d.e1);
    x(d.var + 1) = off.dot(d.e2);
  }
  return x;
}

JerkProblem build_jerk_problem(const KeyMatrix& inputs, const std::vector<double>& durations, StartState start,
                               std::vector<PortalDisk> disks) {
  JerkProblem p;
  p.n = static_cast<int>(durations.size());
  p.durations = durations;
  const int n = p.n;
  std::vector<int> disk_of(static_cast<size_t>(n + 1), -1);
  for (size_t d = 0; d < disks.size(); ++d) disk_of[static_cast<size_t>(disks[d].joint)] = static_cast<int>(d);

  p.joint_var.assign(static_cast<size_t>(n + 1), -1);
  p.joint_scale.assign(static_cast<size_t>(n + 1), 1.0);
  int vars = 0;
  for (int j = 1; j < n; ++j) {
    p.joint_var[static_cast<size_t>(j)] = vars;
    p.joint_scale[static_cast<size_t>(j)] = 0.5 * (durations[static_cast<size_t>(j - 1)] + durations[static_cast<size_t>(j)]);
    const int d = disk_of[static_cast<size_t>(j)];
    if (d >= 0) disks[static_cast<size_t>(d)].var = vars + kJointDerivatives;
    vars += variable_count(d >= 0);
  }
  p.disks = std::move(disks);
  p.b = Eigen::VectorXd::Zero(vars);

  // Inserted in place, column by column, into room reserved for the block-tridiagonal pattern:
  // a triplet list would be 16x the matrix, and allocations that size come back from the
  // kernel as fresh pages on every call.
  p.A.resize(vars, vars);
  {
    Eigen::VectorXi room = Eigen::VectorXi::Zero(vars);
    for (int j = 1; j < n; ++j) {
      int reach = 0;
      for (int k = std::max(1, j - 1); k <= std::min(n - 1, j + 1); ++k) reach += variable_count(disk_of[static_cast<size_t>(k)] >= 0);
      for (int v = 0; v < variable_count(disk_of[static_cast<size_t>(j)] >= 0); ++v) room(p.joint_var[static_cast<size_t>(j)] + v) = reach;
    }
    p.A.reserve(room);
  }
  for (int i = 0; i < n; ++i) {
    const double T = durations[static_cast<size_t>(i)];
    const Eigen::Matrix<double, 6, 6> C = hermite_coefficients(T);
    const Eigen::Matrix<double, 6, 6> H = C.transpose() * jerk_energy(T) * C;
    // The segment's Hermite data for the three axes, row 6a + e, as G x + h.
    std::vector<int> global;
    Eigen::Matrix<double, 18, 16> G = Eigen::Matrix<double, 18, 16>::Zero();
    Eigen::Matrix<double, 18, 1> h = Eigen::Matrix<double, 18, 1>::Zero();
    for (int side = 0; side < 2; ++side) {
      const int k = i + side;
      const bool interior = k > 0 && k < n;
      const int d = disk_of[static_cast<size_t>(k)];
      const int local = static_cast<int>(global.size());
      if (interior)
        for (int v = 0; v < variable_count(d >= 0); ++v) global.push_back(p.joint_var[static_cast<size_t>(k)] + v);
      const double Tj = p.joint_scale[static_cast<size_t>(k)];
      for (int a = 0; a < 3; ++a) {
        const int row = 6 * a + 3 * side;
        if (d >= 0) {
          const auto& disk = p.disks[static_cast<size_t>(d)];
          G(row, local + 6) = disk.e1(a);
          G(row, local + 7) = disk.e2(a);
          h(row) = disk.centre(a);
        } else {
          h(row) = inputs(k, a);
        }
        if (interior) {
          G(row + 1, local + a) = 1 / Tj;
          G(row + 2, local + 3 + a) = 1 / (Tj * Tj);
        } else if (k == 0 && start == StartState::Given) {
          h(row + 1) = inputs(n + 1, a);
          h(row + 2) = inputs(n + 2, a);
        }
      }
    }
    const int L = static_cast<int>(global.size());
    Eigen::Matrix<double, 18, 16> HG = Eigen::Matrix<double, 18, 16>::Zero();
    Eigen::Matrix<double, 18, 1> Hh;
    for (int a = 0; a < 3; ++a) {
      HG.middleRows<6>(6 * a) = H * G.middleRows<6>(6 * a);
      Hh.segment<6>(6 * a) = H * h.segment<6>(6 * a);
    }
    // Fixed 16-column blocks (zero past L): no allocation per segment.
    const Eigen::Matrix<double, 16, 16> Aloc = G.transpose() * HG;
    const Eigen::Matrix<double, 16, 1> bloc = G.transpose() * Hh;
    p.c += h.dot(Hh);
    for (int r = 0; r < L; ++r) {
      p.b(global[static_cast<size_t>(r)]) += bloc(r);
      for (int q = 0; q < L; ++q) p.A.coeffRef(global[static_cast<size_t>(r)], global[static_cast<size_t>(q)]) += Aloc(r, q);
    }
  }
  // Eigen's makeCompressed reads past the index arrays of a 0 x 0 matrix (ASan).
  if (vars > 0) p.A.makeCompressed();
  else p.A = Eigen::SparseMatrix<double>(0, 0);
  return p;
}

}  // namespace dronecine::trajectory
