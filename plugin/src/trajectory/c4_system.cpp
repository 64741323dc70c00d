#include "trajectory/c4_system.hpp"

#include <Eigen/OrderingMethods>
#include <Eigen/SparseLU>
#include <cmath>

#include "common/error.hpp"

namespace dronecine::trajectory {

Eigen::Matrix<double, 6, 6> hermite_coefficients(double T) {
  const double T2 = T * T, T3 = T2 * T, T4 = T3 * T, T5 = T4 * T;
  Eigen::Matrix<double, 6, 6> C = Eigen::Matrix<double, 6, 6>::Zero();
  C(0, 0) = 1;
  C(1, 1) = 1;
  C(2, 2) = 0.5;
  //            p0            v0              a0               p1           v1              a1
  C.row(3) << -20 / (2 * T3), -12 / (2 * T2), -3 / (2 * T), 20 / (2 * T3), -8 / (2 * T2), 1 / (2 * T);
  C.row(4) << 30 / (2 * T4), 16 / (2 * T3), 3 / (2 * T2), -30 / (2 * T4), 14 / (2 * T3), -2 / (2 * T2);
  C.row(5) << -12 / (2 * T5), -6 / (2 * T4), -1 / (2 * T3), 12 / (2 * T5), -6 / (2 * T4), 1 / (2 * T3);
  return C;
}

Eigen::Matrix<double, 6, 6> jerk_energy(double T) {
  Eigen::Matrix<double, 6, 6> W = Eigen::Matrix<double, 6, 6>::Zero();
  const double T2 = T * T, T3 = T2 * T, T4 = T3 * T, T5 = T4 * T;
  W(3, 3) = 36 * T;
  W(3, 4) = W(4, 3) = 72 * T2;
  W(3, 5) = W(5, 3) = 120 * T3;
  W(4, 4) = 192 * T3;
  W(4, 5) = W(5, 4) = 360 * T4;
  W(5, 5) = 720 * T5;
  return W;
}

namespace {

// Where entry m of a segment's y vector comes from: an input (key point, or the given start
// velocity / acceleration), an interior joint unknown, or a fixed zero (rest at an end).
struct Source {
  enum Kind { Key, Unknown, Zero } kind;
  int index;
};

Source source_of(int segment, int m, int n, StartState start) {
  const int joint = segment + (m >= 3 ? 1 : 0);
  const int local = m % 3;
  if (local == 0) return {Source::Key, joint};
  if (joint == 0 && start == StartState::Given) return {Source::Key, n + local};
  if (joint == 0 || joint == n) return {Source::Zero, 0};
  return {Source::Unknown, 2 * (joint - 1) + (local - 1)};
}

}  // namespace

KeyMatrix with_start_state(const KeyMatrix& keys, const Vec3& velocity, const Vec3& acceleration) {
  KeyMatrix out(keys.rows() + 2, 3);
  out.topRows(keys.rows()) = keys;
  out.row(keys.rows()) = velocity.transpose();
  out.row(keys.rows() + 1) = acceleration.transpose();
  return out;
}

C4System::C4System(std::vector<double> durations, Energy energy, StartState start)
    : durations_(std::move(durations)), start_(start) {
  const int n = segment_count();
  if (n < 1) fail(Status::InvalidArgument, "a trajectory needs at least 2 key points, got ", n + 1);
  for (int i = 0; i < n; ++i)
    if (!(durations_[static_cast<size_t>(i)] > 0 && std::isfinite(durations_[static_cast<size_t>(i)])))
      fail(Status::InvalidArgument, "segment ", i, " duration must be > 0, got ", durations_[static_cast<size_t>(i)]);

  const int m = 2 * (n - 1);
  const int inputs = input_count();
  std::vector<Eigen::Matrix<double, 6, 6>> C(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) C[static_cast<size_t>(i)] = hermite_coefficients(durations_[static_cast<size_t>(i)]);

  // M D + B k = 0 from C3 and C4 at each interior joint j (segment j-1 end = segment j start).
  // Rows are scaled by T^order of the shorter side so short and long segments weigh alike.
  // Joint j's rows reach only the unknowns of joints j-1..j+1: M is block tridiagonal, so its
  // sparse LU costs O(n) and so does each solve.
  std::vector<Eigen::Triplet<double>> mt, bt;
  mt.reserve(static_cast<size_t>(12 * m));
  bt.reserve(static_cast<size_t>(12 * m));
  for (int j = 1; j < n; ++j) {
    for (int order = 3; order <= 4; ++order) {
      const int row = 2 * (j - 1) + (order - 3);
      const double Tl = durations_[static_cast<size_t>(j - 1)], Tr = durations_[static_cast<size_t>(j)];
      const double scale = std::pow(std::min(Tl, Tr), order);
      const Eigen::Matrix<double, 1, 6> left = derivative_row(Tl, order) * C[static_cast<size_t>(j - 1)];
      const Eigen::Matrix<double, 1, 6> right = -derivative_row(0, order) * C[static_cast<size_t>(j)];
      for (int side = 0; side < 2; ++side) {
        const auto& w = side == 0 ? left : right;
        const int seg = j - 1 + side;
        for (int e = 0; e < 6; ++e) {
          const Source src = source_of(seg, e, n, start_);
          if (src.kind == Source::Key) bt.emplace_back(row, src.index, scale * w(e));
          else if (src.kind == Source::Unknown) mt.emplace_back(row, src.index, scale * w(e));
        }
      }
    }
  }
  B_.resize(m, inputs);
  B_.setFromTriplets(bt.begin(), bt.end());
  if (m > 0) {
    Eigen::SparseMatrix<double> M(m, m);
    M.setFromTriplets(mt.begin(), mt.end());
    M.makeCompressed();
    auto lu = std::make_shared<Lu>();
    lu->compute(M);
    if (lu->info() != Eigen::Success) fail(Status::Degenerate, "the C4 system is singular for these segment durations");
    lu_ = std::move(lu);
  }

  if (energy == Energy::Skip) return;
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(m, inputs);
  if (m > 0) S = lu_->solve(Eigen::MatrixXd(B_));
  S = -S;
  if (!S.allFinite()) fail(Status::Degenerate, "the C4 system is singular for these segment durations");
  Q_ = Eigen::MatrixXd::Zero(inputs, inputs);
  Eigen::Matrix<double, 6, Eigen::Dynamic> P(6, inputs);
  for (int i = 0; i < n; ++i) {
    P.setZero();
    for (int e = 0; e < 6; ++e) {
      const Source src = source_of(i, e, n, start_);
      if (src.kind == Source::Key) P(e, src.index) = 1;
      else if (src.kind == Source::Unknown) P.row(e) = S.row(src.index);
    }
    const double T = durations_[static_cast<size_t>(i)];
    const Eigen::Matrix<double, 6, 6> H = C[static_cast<size_t>(i)].transpose() * jerk_energy(T) * C[static_cast<size_t>(i)];
    Q_.noalias() += P.transpose() * (H * P);
  }
  Q_ = 0.5 * (Q_ + Q_.transpose()).eval();
}

PiecewiseQuintic C4System::interpolate(const KeyMatrix& keys) const {
  const int n = segment_count();
  if (keys.rows() != input_count())
    fail(Status::InvalidArgument, "expected ", input_count(), " input rows (", n + 1, " key points",
         start_ == StartState::Given ? " and the start velocity and acceleration" : "", "), got ", keys.rows());
  Eigen::Matrix<double, Eigen::Dynamic, 3> D(2 * (n - 1), 3);
  if (lu_) {
    D = lu_->solve(Eigen::MatrixXd(B_ * keys));
    D = -D;
    if (!D.allFinite()) fail(Status::Degenerate, "the C4 system is singular for these segment durations");
  }
  std::vector<SegmentCoeffs> coeffs(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    Eigen::Matrix<double, 6, 3> y = Eigen::Matrix<double, 6, 3>::Zero();
    y.row(0) = keys.row(i);
    y.row(3) = keys.row(i + 1);
    if (i > 0) y.row(1) = D.row(2 * (i - 1)), y.row(2) = D.row(2 * (i - 1) + 1);
    else if (start_ == StartState::Given) y.row(1) = keys.row(n + 1), y.row(2) = keys.row(n + 2);
    if (i + 1 < n) y.row(4) = D.row(2 * i), y.row(5) = D.row(2 * i + 1);
    coeffs[static_cast<size_t>(i)] = (hermite_coefficients(durations_[static_cast<size_t>(i)]) * y).transpose();
  }
  return PiecewiseQuintic(durations_, std::move(coeffs));
}

double C4System::jerk_integral(const KeyMatrix& keys) const {
  if (Q_.size() == 0) fail(Status::Internal, "C4System::jerk_integral on a system built without its energy form");
  return (keys.transpose() * Q_ * keys).trace();
}

}  // namespace dronecine::trajectory
