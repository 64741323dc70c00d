#pragma once
// The framing library of section 7.1: named framings, each a box of (alpha, phi, theta)
// intervals in the Drone Toric Space relative to one or two targets, loaded from JSON
// (samples/framings.json) and validated on load.
#include <string>
#include <vector>

#include "geometry/types.hpp"

namespace dronecine::framing {

struct Interval {
  double lo = 0, hi = 0;
  double centre() const { return 0.5 * (lo + hi); }
  double width() const { return hi - lo; }
  bool contains(double v) const { return v >= lo && v <= hi; }
};

struct Framing {
  std::string name;
  int target_count = 2;   // 1 or 2
  int subject = 0;        // one-target framings: 0 = target A, 1 = target B
  // Two targets: alpha in radians (the file says degrees). One target: alpha is the
  // distance to the target in metres (the DTS sphere radius).
  Interval alpha, phi, theta;
};

struct FramingLibrary {
  std::vector<Framing> framings;
  int find(const std::string& name) const;  // index or -1
};

// Throws Error(BadFormat) naming the framing and field (unknown target count, empty or
// inverted interval, values outside the DTS ranges, duplicate names), Error(Io) for files.
FramingLibrary parse_framing_library(const std::string& json_text, const std::string& origin);
FramingLibrary load_framing_library(const std::string& path);

}  // namespace dronecine::framing
