#pragma once
// What the planners return: a polyline through portal centres with the status vocabulary of
// STYLE.md (OMPL's: exact, approximate, no path, invalid start, invalid goal, timeout).
#include <cstdint>
#include <vector>

#include "geometry/types.hpp"

namespace dronecine::plan {

using geometry::Vec3;

enum class PlanStatus : int { Exact = 0, Approximate = 1, NoPath = 2, InvalidStart = 3, InvalidGoal = 4, Timeout = 5 };
const char* status_name(PlanStatus s);

// Node ids in a path: portal indices, or these for the inserted endpoints.
constexpr int32_t kStartNode = -1;
constexpr int32_t kGoalNode = -2;

struct Path {
  PlanStatus status = PlanStatus::NoPath;
  std::vector<Vec3> points;            // metres, world frame
  std::vector<int32_t> nodes;          // one per point
  std::vector<int32_t> sketch_index;   // sketch planner: resampled sketch index per point
  double cost = 0;                     // in the planner's metric
  double length = 0;                   // metres along the polyline
  int64_t expansions = 0;              // A* nodes expanded
  bool found() const { return status == PlanStatus::Exact || status == PlanStatus::Approximate; }
};

double polyline_length(const std::vector<Vec3>& pts);

}  // namespace dronecine::plan
