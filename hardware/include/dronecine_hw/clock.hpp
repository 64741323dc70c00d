#pragma once
// Time for everything in hardware/: links, emulators, trackers and the safety supervisor take
// `now` from a Clock, so tests step a FakeClock and never depend on wall time.

namespace dronecine::hw {

// Monotonic seconds since an arbitrary origin.
class Clock {
 public:
  virtual ~Clock() = default;
  virtual double now() const = 0;
};

// std::chrono::steady_clock, seconds since the clock object was created.
class SteadyClock final : public Clock {
 public:
  SteadyClock();
  double now() const override;

 private:
  long long origin_ns_;
};

// A clock that only moves when told; throws std::invalid_argument on a step backwards or a
// non-finite value, because time going backwards would hide bugs in staleness logic.
class FakeClock final : public Clock {
 public:
  explicit FakeClock(double start = 0.0);
  double now() const override { return now_; }
  void advance(double dt);
  void set(double t);

 private:
  double now_;
};

}  // namespace dronecine::hw
