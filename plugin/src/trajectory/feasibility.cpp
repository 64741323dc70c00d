#include "trajectory/feasibility.hpp"

#include <algorithm>
#include <cmath>

#include "common/error.hpp"

namespace dronecine::trajectory {

namespace {
// Stretch a little past the measured ratio: peaks between samples can exceed the samples.
constexpr double kRetimeMargin = 1.02;
constexpr int kLocalRounds = 6;
constexpr int kUniformRoundsGiven = 8;

double ratio(const SegmentPeaks& p, const DynamicLimits& l) {
  return std::max(p.speed / l.max_speed, std::sqrt(p.acceleration / l.max_acceleration));
}

SegmentPeaks overall(const std::vector<SegmentPeaks>& peaks) {
  SegmentPeaks o;
  for (const auto& p : peaks) o.speed = std::max(o.speed, p.speed), o.acceleration = std::max(o.acceleration, p.acceleration);
  return o;
}

double total(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return s;
}
}  // namespace

std::vector<double> allocate_times(const KeyMatrix& keys, const TimeAllocation& alloc, const DynamicLimits& limits,
                                   StartState start) {
  const int n = static_cast<int>(keys.rows()) - 1;
  std::vector<double> T(static_cast<size_t>(std::max(n, 0)));
  const double v = std::min(alloc.nominal_speed, limits.max_speed);
  for (int i = 0; i < n; ++i) {
    const double L = (keys.row(i + 1) - keys.row(i)).norm();
    T[static_cast<size_t>(i)] = std::max(alloc.min_segment_time, L / v);
  }
  if (n > 0) {
    const double ramp = v / (2 * limits.max_acceleration);
    if (start == StartState::AtRest) T.front() += ramp;
    T.back() += ramp;
  }
  return T;
}

std::vector<SegmentPeaks> measure_peaks(const PiecewiseQuintic& curve) {
  std::vector<SegmentPeaks> out(static_cast<size_t>(curve.segment_count()));
  for (int i = 0; i < curve.segment_count(); ++i) {
    const double T = curve.segment_durations()[static_cast<size_t>(i)];
    auto& p = out[static_cast<size_t>(i)];
    for (int k = 0; k <= kPeakSamples; ++k) {
      const double s = T * k / kPeakSamples;
      p.speed = std::max(p.speed, curve.segment_evaluate(i, s, 1).norm());
      p.acceleration = std::max(p.acceleration, curve.segment_evaluate(i, s, 2).norm());
    }
  }
  return out;
}

RetimeResult retime(const KeyMatrix& keys, std::vector<double> durations, const DynamicLimits& limits,
                    StartState start) {
  const double original = total(durations);
  // Stretching can run away (below); durations that overflow are the same failure.
  const auto solve = [&] {
    for (double T : durations)
      if (!std::isfinite(T)) fail(Status::Degenerate, "re-timing cannot bring the curve within the limits from this start state");
    return C4System(durations, C4System::Energy::Skip, start).interpolate(keys);
  };
  RetimeResult r;
  r.curve = solve();
  auto peaks = measure_peaks(r.curve);
  const std::vector<double> allocated = durations;
  const double allocated_worst = ratio(overall(peaks), limits);
  for (int round = 0; round < kLocalRounds; ++round) {
    bool changed = false;
    for (size_t i = 0; i < durations.size(); ++i) {
      const double q = ratio(peaks[i], limits);
      if (q > 1) durations[i] *= q * kRetimeMargin, changed = true;
    }
    if (!changed) break;
    r.retimed = true;
    r.curve = solve();
    peaks = measure_peaks(r.curve);
  }
  // Stretching one segment of a curve that leaves with a given velocity can raise its peak
  // instead: the joint's derivatives come from the short neighbour, and the long segment
  // swings out further the longer it is (a replan in default.json went from 4 times the
  // limits to 961 times in six rounds, then to infinity). Then all segments are stretched
  // alike from the allocated times, which scales the swing-out down with the rest.
  if (ratio(overall(peaks), limits) > allocated_worst) {
    durations = allocated;
    r.curve = solve();
    peaks = measure_peaks(r.curve);
  }
  for (int round = 0; round < (start == StartState::Given ? kUniformRoundsGiven : 1); ++round) {
    const double worst = ratio(overall(peaks), limits);
    if (worst <= 1) break;
    r.retimed = true;
    for (double& T : durations) T *= worst * kRetimeMargin;
    r.curve = solve();
    peaks = measure_peaks(r.curve);
  }
  r.peak = overall(peaks);
  // At rest one uniform round always suffices (the peaks scale as 1/T and 1/T^2); a given
  // start velocity does not scale, and a curve still above the limits after the rounds is
  // one the drone cannot fly from this state.
  if (start == StartState::Given && ratio(r.peak, limits) > 1)
    fail(Status::Degenerate, "re-timing cannot bring the curve within the limits from this start state (",
         ratio(r.peak, limits), " times the limits)");
  r.slowdown = total(durations) / original;
  return r;
}

}  // namespace dronecine::trajectory
