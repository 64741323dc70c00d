#include "dronecine_hw/clock.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

namespace dronecine::hw {

namespace {
long long steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}
}  // namespace

SteadyClock::SteadyClock() : origin_ns_(steady_ns()) {}

double SteadyClock::now() const { return static_cast<double>(steady_ns() - origin_ns_) * 1e-9; }

FakeClock::FakeClock(double start) : now_(0.0) { set(start); }

void FakeClock::advance(double dt) {
  if (!std::isfinite(dt) || dt < 0)
    throw std::invalid_argument("FakeClock::advance: dt must be finite and >= 0, got " + std::to_string(dt));
  now_ += dt;
}

void FakeClock::set(double t) {
  if (!std::isfinite(t) || t < now_)
    throw std::invalid_argument("FakeClock::set: time must be finite and not before " + std::to_string(now_) +
                                ", got " + std::to_string(t));
  now_ = t;
}

}  // namespace dronecine::hw
