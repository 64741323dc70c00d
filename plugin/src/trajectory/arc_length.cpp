#include "trajectory/arc_length.hpp"

#include <algorithm>
#include <cmath>

#include "common/error.hpp"

namespace dronecine::trajectory {

namespace {
// Step of the finite differences for tangent and curvature: small against any curve feature
// the drone can follow, large against the ~1e-12 m noise of time_at.
constexpr double kDiffStep = 1e-3;
}  // namespace

ArcLength::ArcLength(const PiecewiseQuintic& curve) : curve_(&curve) {
  if (curve.empty()) fail(Status::NotReady, "arc length of an empty trajectory");
  t_.push_back(0);
  s_.push_back(0);
  for (int i = 0; i < curve.segment_count(); ++i) {
    const double t0 = curve.segment_start(i), T = curve.segment_durations()[static_cast<size_t>(i)];
    for (int k = 1; k <= kSubdivisions; ++k) {
      const double a = t0 + T * (k - 1) / kSubdivisions, b = t0 + T * k / kSubdivisions;
      t_.push_back(b);
      s_.push_back(s_.back() + integrate(a, b));
    }
  }
}

double ArcLength::integrate(double t0, double t1) const {
  static const double x[5] = {0.0, -0.5384693101056831, 0.5384693101056831, -0.9061798459386640, 0.9061798459386640};
  static const double w[5] = {0.5688888888888889, 0.4786286704993665, 0.4786286704993665, 0.2369268850561891,
                              0.2369268850561891};
  const double h = 0.5 * (t1 - t0), c = 0.5 * (t0 + t1);
  double sum = 0;
  for (int k = 0; k < 5; ++k) sum += w[k] * curve_->evaluate(c + h * x[k], 1).norm();
  return h * sum;
}

double ArcLength::length_at(double t) const {
  const double tc = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, t_.back());
  const auto it = std::upper_bound(t_.begin(), t_.end(), tc);
  const size_t k = std::min(static_cast<size_t>(std::max<std::ptrdiff_t>(it - t_.begin() - 1, 0)), t_.size() - 2);
  return s_[k] + integrate(t_[k], tc);
}

double ArcLength::time_at(double u) const {
  const double uc = std::clamp(std::isfinite(u) ? u : 0.0, 0.0, length());
  const auto it = std::upper_bound(s_.begin(), s_.end(), uc);
  const size_t k = std::min(static_cast<size_t>(std::max<std::ptrdiff_t>(it - s_.begin() - 1, 0)), s_.size() - 2);
  double lo = t_[k], hi = t_[k + 1];
  if (!(s_[k + 1] > s_[k])) return lo;
  // Safeguarded Newton: ds/dt = speed, which vanishes at the rest points; fall back to
  // bisection whenever the step leaves the bracket.
  double t = lo + (hi - lo) * (uc - s_[k]) / (s_[k + 1] - s_[k]);
  for (int iter = 0; iter < 30; ++iter) {
    const double f = s_[k] + integrate(t_[k], t) - uc;
    if (std::abs(f) < 1e-12 * (1 + length())) break;
    if (f > 0) hi = t;
    else lo = t;
    const double speed = curve_->evaluate(t, 1).norm();
    double next = speed > 0 ? t - f / speed : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    t = next;
  }
  return t;
}

Vec3 ArcLength::tangent(double u) const {
  const double a = std::max(0.0, u - kDiffStep), b = std::min(length(), u + kDiffStep);
  const Vec3 d = point(b) - point(a);
  if (d.norm() > 0) return d.normalized();
  const Vec3 v = curve_->evaluate(curve_->duration() * 0.5, 1);
  return v.norm() > 0 ? Vec3(v.normalized()) : Vec3::UnitX();
}

Vec3 ArcLength::curvature(double u) const {
  const double h = kDiffStep;
  if (length() < 4 * h) return Vec3::Zero();
  const double c = std::clamp(u, h, length() - h);
  return (point(c + h) - 2 * point(c) + point(c - h)) / (h * h);
}

}  // namespace dronecine::trajectory
