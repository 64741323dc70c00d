#pragma once
// What a run keeps of its per-tick samples: the latest one, streaming statistics, the CSV
// row written as it happens, and evenly thinned series for the plots. Memory stays flat
// however long the run (an hour at 30 Hz with four drones is 432 000 samples).
#include <array>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "dronecine/dronecine.h"

namespace host {

struct Sample {  // one drone, one tick
  double t = 0;
  dc_drone_state state{};
  double gimbal_tilt = 0;
  dc_drone_output out{};
  dc_framing_metrics framing{};  // actual against requested (zeros when not framing)
  int framed = 0;                // 1 if `framing` is meaningful
  int targets_visible = 0;       // framed targets on screen and unoccluded
  double tracking_error = -1;    // m from the current smoothed trajectory (-1: none)
  double clearance = 0;          // m to static geometry and obstacles
};

// At most `cap` items of an unbounded stream, evenly spaced: when full, every other item
// goes and from then on one in twice as many is kept. Exact while the stream is short.
template <typename T>
class Thinned {
 public:
  explicit Thinned(size_t cap = 4096) : cap_(cap < 2 ? 2 : cap) {}
  void push(const T& v) {
    if (seen_++ % stride_ == 0) {
      items_.push_back(v);
      if (items_.size() >= cap_) thin();
    }
  }
  const std::vector<T>& items() const { return items_; }
  uint64_t seen() const { return seen_; }
  bool empty() const { return items_.empty(); }

 private:
  void thin() {
    size_t w = 0;
    for (size_t r = 0; r < items_.size(); r += 2) items_[w++] = items_[r];
    items_.resize(w);
    stride_ *= 2;
  }
  size_t cap_;
  uint64_t seen_ = 0, stride_ = 1;
  std::vector<T> items_;
};

struct Stat {
  double mean = 0, max = 0, median = 0;
  int64_t n = 0;
};

// Count, mean and max exact; the median exact up to 2048 values, then over an evenly thinned
// subsample of 1024-2048 of them: memory stays flat after about a minute at 30 Hz.
class StreamStat {
 public:
  void add(double v);
  Stat stat() const;

 private:
  int64_t n_ = 0;
  double sum_ = 0, max_ = 0;
  Thinned<double> sub_{2048};
};

// Per hazard kind, from the clearances dc_step reports each tick (safety_report.hpp).
struct SafetyKindTally {
  int under_radius = 0;   // ticks with clearance < radius (contact)
  int under_margin = 0;   // ticks with clearance < radius + margin
  double min_clearance = INFINITY;  // m, centre to surface
};

struct SafetyTally {
  std::array<SafetyKindTally, DC_HAZARD_KIND_COUNT> kind{};
  int ticks = 0, filtered = 0, dodging = 0, escaping = 0;
  double radius = 0, margin = 0;
  void add(const dc_drone_output& out);
  int contact_ticks() const;        // ticks under the radius against anything
  double min_clearance() const;     // over every kind
  int worst_kind() const;           // kind of the smallest clearance, -1 none
};

struct PlotPoint {
  double t, position, size, view_angle;
};

class SampleLog {
 public:
  void add(const Sample& s);
  // Streams one CSV row per sample to `file` from now on (the header is written here).
  void stream_csv(const std::string& file);
  // Tests that check every tick keep every sample from now on (unbounded: not for long runs).
  void keep_history() { keep_history_ = true; }
  const std::vector<Sample>& history() const { return history_; }
  bool keeps_history() const { return keep_history_; }

  // The vector-like part the run loop and tests use.
  bool empty() const { return count_ == 0; }
  int64_t size() const { return count_; }
  const Sample& back() const { return last_; }

  StreamStat track, plan_ms, smooth_ms, err_position, err_size, err_view;
  int plans = 0, framed = 0, visible_all = 0, hard = 0;
  double min_clearance = INFINITY;
  Thinned<PlotPoint> plot{2048};  // framed samples, for the framing-error plot
  Thinned<dc_vec3> flown{2048};   // positions, for the top view
  Thinned<dc_vec3> viewpoints{1024};  // each request's viewpoint where it changes, for the top view
  SafetyTally safety;        // radius and margin set when the drone is added

 private:
  int64_t count_ = 0;
  Sample last_{};
  std::unique_ptr<std::ofstream> csv_;
  bool keep_history_ = false;
  std::vector<Sample> history_;
};

}  // namespace host
