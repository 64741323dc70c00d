#include "trajectory/disk_qcqp.hpp"

#include <algorithm>
#include <cmath>

namespace dronecine::trajectory {

namespace {

// Fraction of the way to the boundary a step may go (Ipopt's tau_min).
constexpr double kToBoundary = 0.99;
// Starting slack for a key point already on (or outside) its disk's rim, relative to r^2:
// an interior-point method needs a strictly positive slack to start from.
constexpr double kMinStartSlack = 1e-2;
// Mean complementarity of the starting point (the objective is scaled to O(1)).
constexpr double kStartMu = 1e-1;

// Largest step in (0, 1] keeping v + a dv > 0 with the fraction-to-boundary rule.
double max_step(const Eigen::VectorXd& v, const Eigen::VectorXd& dv) {
  double a = 1;
  for (Eigen::Index i = 0; i < v.size(); ++i)
    if (dv(i) < 0) a = std::min(a, -kToBoundary * v(i) / dv(i));
  return a;
}

// Symmetric positive definite band matrix and its Cholesky factor, in place: column j holds
// entries (j..j+b, j). reset() restores the matrix it was built from, add() changes an entry
// of the lower triangle within the band.
class BandCholesky {
 public:
  // min_bandwidth: entries add() will touch beyond P's own band (1 for the disks' blocks).
  BandCholesky(const Eigen::SparseMatrix<double>& P, int min_bandwidth) : n_(static_cast<int>(P.rows())), b_(min_bandwidth) {
    for (int k = 0; k < P.outerSize(); ++k)
      for (Eigen::SparseMatrix<double>::InnerIterator it(P, k); it; ++it)
        b_ = std::max(b_, static_cast<int>(std::abs(it.row() - it.col())));
    base_.assign(static_cast<size_t>(n_) * (b_ + 1), 0.0);
    for (int k = 0; k < P.outerSize(); ++k)
      for (Eigen::SparseMatrix<double>::InnerIterator it(P, k); it; ++it)
        if (it.row() >= it.col()) at(base_, static_cast<int>(it.row()), static_cast<int>(it.col())) = it.value();
    band_ = base_;
  }
  void reset() { std::copy(base_.begin(), base_.end(), band_.begin()); }
  void add(int i, int j, double v) { at(band_, i, j) += v; }
  // Right-looking band Cholesky; false if the matrix is not (numerically) positive definite.
  bool factorize() {
    for (int j = 0; j < n_; ++j) {
      double& d = at(band_, j, j);
      if (!(d > 0) || !std::isfinite(d)) return false;
      d = std::sqrt(d);
      const int last = std::min(n_ - 1, j + b_);
      for (int i = j + 1; i <= last; ++i) at(band_, i, j) /= d;
      for (int k = j + 1; k <= last; ++k) {
        const double lkj = at(band_, k, j);
        if (lkj == 0) continue;
        for (int i = k; i <= last; ++i) at(band_, i, k) -= at(band_, i, j) * lkj;
      }
    }
    return true;
  }
  void solve_in_place(Eigen::VectorXd& x) const {
    for (int j = 0; j < n_; ++j) {
      x(j) /= cat(j, j);
      const int last = std::min(n_ - 1, j + b_);
      for (int i = j + 1; i <= last; ++i) x(i) -= cat(i, j) * x(j);
    }
    for (int j = n_ - 1; j >= 0; --j) {
      const int last = std::min(n_ - 1, j + b_);
      double v = x(j);
      for (int i = j + 1; i <= last; ++i) v -= cat(i, j) * x(i);
      x(j) = v / cat(j, j);
    }
  }

 private:
  double& at(std::vector<double>& m, int i, int j) const { return m[static_cast<size_t>(j) * (b_ + 1) + (i - j)]; }
  double cat(int i, int j) const { return band_[static_cast<size_t>(j) * (b_ + 1) + (i - j)]; }
  int n_ = 0, b_ = 0;
  std::vector<double> base_, band_;
};

struct Newton {
  Eigen::VectorXd dx, ds, dl;
};

}  // namespace

DiskQcqpResult solve_disk_qcqp(const DiskQcqp& p, const Eigen::VectorXd& x0, int max_iterations, double tolerance,
                               double feasibility_tolerance) {
  const int m = static_cast<int>(p.var.size());
  DiskQcqpResult out;
  out.x = x0;
  Eigen::VectorXd& x = out.x;

  // K = P plus each disk's 2x2 block, factorised in band storage: P is banded in the
  // variables' order (the jerk problem's half-bandwidth is 15), so a band Cholesky costs
  // O(n b^2) with no symbolic work, no permutation and no allocation per iteration.
  BandCholesky chol(p.P, m > 0 ? 1 : 0);

  const auto xu = [&](int d) { return x(p.var[static_cast<size_t>(d)]); };
  const auto xw = [&](int d) { return x(p.var[static_cast<size_t>(d)] + 1); };
  const auto g = [&](int d) {
    const double r = p.radius[static_cast<size_t>(d)];
    return xu(d) * xu(d) + xw(d) * xw(d) - r * r;
  };
  Eigen::VectorXd s(m), l(m);
  for (int d = 0; d < m; ++d) {
    const double r2 = p.radius[static_cast<size_t>(d)] * p.radius[static_cast<size_t>(d)];
    s(d) = std::max(-g(d), kMinStartSlack * r2);
    l(d) = kStartMu / s(d);
  }
  const double dual_scale = 1 + p.q.lpNorm<Eigen::Infinity>();

  Eigen::VectorXd rd(x.size()), rp(m), rhs(x.size());
  // Solves the Newton system for complementarity residual rc (s_d l_d target minus current).
  const auto solve = [&](const Eigen::VectorXd& rc) {
    rhs = -rd;
    for (int d = 0; d < m; ++d) {
      const int u = p.var[static_cast<size_t>(d)];
      const double f = (rc(d) + l(d) * rp(d)) / s(d);
      rhs(u) -= 2 * xu(d) * f;
      rhs(u + 1) -= 2 * xw(d) * f;
    }
    Newton n;
    n.dx = rhs;
    chol.solve_in_place(n.dx);
    n.ds.resize(m);
    n.dl.resize(m);
    for (int d = 0; d < m; ++d) {
      const int u = p.var[static_cast<size_t>(d)];
      n.ds(d) = -rp(d) - 2 * xu(d) * n.dx(u) - 2 * xw(d) * n.dx(u + 1);
      n.dl(d) = (rc(d) - l(d) * n.ds(d)) / s(d);
    }
    return n;
  };

  for (out.iterations = 0;; ++out.iterations) {
    rd = p.P * x + p.q;
    for (int d = 0; d < m; ++d) {
      const int u = p.var[static_cast<size_t>(d)];
      rd(u) += 2 * l(d) * xu(d);
      rd(u + 1) += 2 * l(d) * xw(d);
      rp(d) = g(d) + s(d);
    }
    const double mu = m > 0 ? s.dot(l) / m : 0.0;
    double violation = 0;
    for (int d = 0; d < m; ++d) violation = std::max(violation, g(d));
    if (rd.lpNorm<Eigen::Infinity>() <= tolerance * dual_scale && mu <= tolerance &&
        violation <= feasibility_tolerance) {
      out.status = DiskQcqpResult::Status::Converged;
      return out;
    }
    if (out.iterations >= max_iterations) {
      out.status = DiskQcqpResult::Status::IterationLimit;
      return out;
    }

    chol.reset();
    for (int d = 0; d < m; ++d) {
      const int u = p.var[static_cast<size_t>(d)];
      const double w = l(d) / s(d), gu = 2 * xu(d), gw = 2 * xw(d);
      chol.add(u, u, 2 * l(d) + w * gu * gu);
      chol.add(u + 1, u, w * gu * gw);
      chol.add(u + 1, u + 1, 2 * l(d) + w * gw * gw);
    }
    if (!chol.factorize()) return out;

    // Predictor (affine scaling), then the corrector aiming at sigma mu with Mehrotra's
    // second-order term, on the same factor.
    const Newton aff = solve(-s.cwiseProduct(l));
    const double a_aff = std::min(max_step(s, aff.ds), max_step(l, aff.dl));
    const double mu_aff = m > 0 ? (s + a_aff * aff.ds).dot(l + a_aff * aff.dl) / m : 0.0;
    const double sigma = mu > 0 ? std::pow(mu_aff / mu, 3) : 0.0;
    const Eigen::VectorXd rc =
        Eigen::VectorXd::Constant(m, sigma * mu) - s.cwiseProduct(l) - aff.ds.cwiseProduct(aff.dl);
    const Newton step = solve(rc);
    const double a = std::min(max_step(s, step.ds), max_step(l, step.dl));
    if (!step.dx.allFinite() || !(a > 0)) return out;
    x += a * step.dx;
    s += a * step.ds;
    l += a * step.dl;
  }
}

}  // namespace dronecine::trajectory
