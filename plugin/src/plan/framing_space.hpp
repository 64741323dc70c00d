#pragma once
// Search states of the framing planner, one 64-byte record per node: the search state
// (StampedStates' cost, parent and stamp << 1 | closed), the node's cached tau coordinates with
// their validity stamp, and the sphere of the arc that gave the node its cost. A tau search
// reads all of them for every neighbour it relaxes, at random over the roadmap; held in four
// arrays they were four cache misses a neighbour (a profile of the 22k roadmap's random set
// had the loads of the state, the tau stamp and the tau coordinates as a third of the
// expansion), now they are one. StampedStates gives it SearchSpace's interface, so best_first
// runs on it with the same expansions in the same order.
#include <cmath>
#include <cstdint>
#include <vector>

#include "plan/astar.hpp"

namespace dronecine::plan {

struct alignas(64) FramingRecord {
  double tau[4] = {0, 0, 0, 0};  // (alpha, phi, theta, z), valid while tau_valid == the tau stamp
  double g = 0;
  int32_t parent = -1;
  uint32_t mark = 0;  // stamp << 1 | closed
  uint32_t tau_valid = 0;
  int32_t via_sphere = -1;  // read only for nodes reached from a portal in this search
};

class FramingSpace : public StampedStates<FramingRecord> {
 public:
  using Node = FramingRecord;

  size_t size() const { return state_.size(); }
  Node& node(size_t i) { return state_[i]; }
  const Node& node(size_t i) const { return state_[i]; }
  // Invalidates every cached tau coordinate.
  void clear_tau() {
    for (Node& s : state_) s.tau_valid = 0;
  }
};

}  // namespace dronecine::plan
