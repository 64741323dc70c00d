#pragma once
// Search states of the framing planner, one 64-byte record per node: the search state
// (SearchSpace's cost, parent, stamp and closed bit), the node's cached tau coordinates with
// their validity stamp, and the sphere of the arc that gave the node its cost. A tau search
// reads all of them for every neighbour it relaxes, at random over the roadmap; held in four
// arrays they were four cache misses a neighbour (a profile of the 22k roadmap's random set
// had the loads of the state, the tau stamp and the tau coordinates as a third of the
// expansion), now they are one. The interface is SearchSpace's, so best_first runs on it
// with the same expansions in the same order.
#include <cmath>
#include <cstdint>
#include <vector>

#include "plan/astar.hpp"

namespace dronecine::plan {

class FramingSpace {
 public:
  struct alignas(64) Node {
    double tau[4] = {0, 0, 0, 0};  // (alpha, phi, theta, z), valid while tau_valid == the tau stamp
    double g = 0;
    int32_t parent = -1;
    uint32_t mark = 0;  // stamp << 1 | closed
    uint32_t tau_valid = 0;
    int32_t via_sphere = -1;  // read only for nodes reached from a portal in this search
  };

  // Grows to n nodes keeping the tau cache (its stamps say what is still valid).
  void reset(size_t n) {
    if (node_.size() < n) {
      node_.resize(n);
      for (Node& s : node_) s.mark = 0;
      stamp_ = 0;
    }
    if (++stamp_ >= (1u << 31)) {
      for (Node& s : node_) s.mark = 0;
      stamp_ = 1;
    }
    open_.clear();
  }
  size_t size() const { return node_.size(); }
  Node& node(size_t i) { return node_[i]; }
  const Node& node(size_t i) const { return node_[i]; }
  // Invalidates every cached tau coordinate.
  void clear_tau() {
    for (Node& s : node_) s.tau_valid = 0;
  }

  bool seen(size_t i) const { return (node_[i].mark >> 1) == stamp_; }
  double g(size_t i) const { return seen(i) ? node_[i].g : INFINITY; }
  int64_t parent(size_t i) const { return node_[i].parent; }
  bool closed(size_t i) const { return node_[i].mark == (stamp_ << 1 | 1u); }
  bool improves(size_t i, double g) const {
    const Node& s = node_[i];
    return !((s.mark >> 1) == stamp_ && ((s.mark & 1u) || s.g <= g));
  }
  bool relax(size_t i, double g, int64_t parent, double f) {
    if (!improves(i, g)) return false;
    Node& s = node_[i];
    if ((s.mark >> 1) != stamp_) s.mark = stamp_ << 1;
    s.g = g;
    s.parent = static_cast<int32_t>(parent);
    open_.push({f, static_cast<int64_t>(i)});
    return true;
  }
  void prefetch(size_t i) const { __builtin_prefetch(node_.data() + i); }
  int64_t pop() {
    while (!open_.empty()) {
      const int64_t i = open_.front().id;
      open_.pop_front();
      if (!(node_[i].mark & 1u)) {
        node_[i].mark |= 1u;
        return i;
      }
    }
    return -1;
  }

 private:
  std::vector<Node> node_;
  uint32_t stamp_ = 0;
  OpenList open_;
};

}  // namespace dronecine::plan
