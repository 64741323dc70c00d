#include "trajectory/piecewise_quintic.hpp"

#include <algorithm>
#include <cmath>

#include "common/error.hpp"

namespace dronecine::trajectory {

Eigen::Matrix<double, 1, 6> derivative_row(double s, int order) {
  Eigen::Matrix<double, 1, 6> r = Eigen::Matrix<double, 1, 6>::Zero();
  double power = 1.0;  // s^(k - order), built up instead of std::pow (this is the hot path)
  for (int k = order; k < 6; ++k) {
    double falling = 1.0;
    for (int m = 0; m < order; ++m) falling *= k - m;
    r(k) = falling * power;
    power *= s;
  }
  return r;
}

PiecewiseQuintic::PiecewiseQuintic(std::vector<double> durations, std::vector<SegmentCoeffs> coeffs)
    : durations_(std::move(durations)), coeffs_(std::move(coeffs)) {
  if (durations_.size() != coeffs_.size())
    fail(Status::Internal, "PiecewiseQuintic: ", durations_.size(), " durations for ", coeffs_.size(), " segments");
  starts_.assign(1, 0.0);
  for (size_t i = 0; i < durations_.size(); ++i) {
    if (!(durations_[i] > 0 && std::isfinite(durations_[i])))
      fail(Status::InvalidArgument, "segment ", i, " duration must be > 0, got ", durations_[i]);
    if (!coeffs_[i].allFinite()) fail(Status::Internal, "PiecewiseQuintic: segment ", i, " has non-finite coefficients");
    starts_.push_back(starts_.back() + durations_[i]);
  }
}

std::pair<int, double> PiecewiseQuintic::locate(double t) const {
  if (empty()) fail(Status::NotReady, "the trajectory is empty");
  const double tc = std::isfinite(t) ? std::clamp(t, 0.0, duration()) : 0.0;
  auto it = std::upper_bound(starts_.begin(), starts_.end(), tc);
  int i = static_cast<int>(it - starts_.begin()) - 1;
  i = std::clamp(i, 0, segment_count() - 1);
  return {i, std::min(tc - starts_[static_cast<size_t>(i)], durations_[static_cast<size_t>(i)])};
}

Vec3 PiecewiseQuintic::segment_evaluate(int i, double s, int order) const {
  return coeffs_[static_cast<size_t>(i)] * derivative_row(s, order).transpose();
}

Vec3 PiecewiseQuintic::evaluate(double t, int order) const {
  if (order < 0 || order > 5) fail(Status::InvalidArgument, "derivative order must be within 0..5, got ", order);
  const auto [i, s] = locate(t);
  return segment_evaluate(i, s, order);
}

Vec3 PiecewiseQuintic::joint(int j) const {
  if (j < segment_count()) return coeffs_[static_cast<size_t>(j)].col(0);
  return segment_evaluate(j - 1, durations_[static_cast<size_t>(j - 1)], 0);
}

double PiecewiseQuintic::jerk_integral() const {
  double total = 0;
  for (int i = 0; i < segment_count(); ++i) {
    const double T = durations_[static_cast<size_t>(i)];
    const auto& c = coeffs_[static_cast<size_t>(i)];
    const Vec3 d = c.col(3), e = c.col(4), f = c.col(5);
    // Closed form of the integral of |6d + 24e s + 60f s^2|^2 over [0, T].
    total += 36 * T * d.squaredNorm() + 144 * T * T * d.dot(e) + 240 * std::pow(T, 3) * d.dot(f) +
             192 * std::pow(T, 3) * e.squaredNorm() + 720 * std::pow(T, 4) * e.dot(f) +
             720 * std::pow(T, 5) * f.squaredNorm();
  }
  return total;
}

}  // namespace dronecine::trajectory
