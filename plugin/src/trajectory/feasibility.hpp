#pragma once
// Time allocation before smoothing and the speed/acceleration check and re-timing after it.
#include <vector>

#include "trajectory/c4_system.hpp"

namespace dronecine::trajectory {

struct DynamicLimits {
  double max_speed = 3.0;         // m/s; AR.Drone 2.0 indoors stays well below its ~5 m/s top speed
  double max_acceleration = 1.5;  // m/s^2; below g tan(12 deg) = 2.08, the most a 12 deg tilt gives
};

struct TimeAllocation {
  // Cruise speed used to turn segment lengths into durations (m/s). Half the speed limit
  // leaves room for the quintic's speed overshoot between key points (a rest-to-rest quintic
  // peaks at 1.875 times its mean speed).
  double nominal_speed = 1.5;
  double min_segment_time = 0.2;  // s; keeps near-coincident key points from giving T -> 0
};

// T_i = max(min_segment_time, L_i / v) with v the nominal speed; the first and last segments
// get v / (2 a_max) more, the time lost accelerating from and braking to rest at a_max (the
// first one not when the curve starts in flight, StartState::Given).
std::vector<double> allocate_times(const KeyMatrix& keys, const TimeAllocation& alloc, const DynamicLimits& limits,
                                   StartState start = StartState::AtRest);

struct SegmentPeaks {
  double speed = 0;
  double acceleration = 0;
};
// Peak speed and acceleration per segment, sampled (kPeakSamples per segment plus the ends).
std::vector<SegmentPeaks> measure_peaks(const PiecewiseQuintic& curve);
constexpr int kPeakSamples = 48;

struct RetimeResult {
  PiecewiseQuintic curve;
  bool retimed = false;
  double slowdown = 1.0;  // new duration / old duration
  SegmentPeaks peak;      // over the whole returned curve
};

// Stretches the segments whose peaks exceed the limits (the key points stay, the curve is
// re-solved), a few rounds; if that does not settle, the whole curve is slowed uniformly,
// which scales speed by 1/s and acceleration by 1/s^2 exactly, so the limits then hold.
// With a given start state (keys as C4System's inputs) the start velocity does not scale, so
// the uniform step repeats a few times; the start state must itself be within the limits.
RetimeResult retime(const KeyMatrix& keys, std::vector<double> durations, const DynamicLimits& limits,
                    StartState start = StartState::AtRest);

}  // namespace dronecine::trajectory
