#pragma once
// The trajectories and followers a C ABI session owns (held by dc_context).
#include <memory>

#include "common/slot_map.hpp"
#include "trajectory/follower.hpp"
#include "trajectory/smoother.hpp"

namespace dronecine::trajectory {

struct StoredTrajectory {
  SmoothResult result;
  double length = 0;  // arc length, computed once
};

struct Session {
  // shared_ptr: a follower keeps its curve alive after the trajectory id is destroyed.
  common::SlotMap<std::shared_ptr<const StoredTrajectory>> trajectories{"trajectory"};
  common::SlotMap<std::shared_ptr<TimeFreeFollower>> followers{"follower"};
};

}  // namespace dronecine::trajectory
