#pragma once
// Search states of the sketch planner: 8 bytes per virtual node (n, m) instead of the 16 of
// SearchSpace. The states of a sketch span (nodes x sketch indices), ~10-20 MB on the 22k
// roadmap, far more than the caches, and a long sketch search reads one state window per arc
// (900k windows for 31k expansions): the reads were half its time, each a miss. Half the size
// puts a window of W = 6 states in one or two cache lines, and the parents, written once per
// recorded cost and read only to trace the path back, live apart.
//
// A state's cost is +inf while unseen and its negation once closed (costs are >= 0; a closed
// 0 is -0.0, whose sign bit marks it too), so "would g improve state i" is one compare:
// !(cost <= g), as SearchSpace::improves. No stamps: the states a search set are reset
// to +inf when the next one starts, which costs what the search touched.
#include <cmath>
#include <cstdint>
#include <vector>

#include "plan/astar.hpp"

namespace dronecine::plan {

class SketchSpace {
 public:
  void reset(size_t n) {
    for (const int64_t i : touched_) cost_[static_cast<size_t>(i)] = INFINITY;
    touched_.clear();
    if (cost_.size() < n) {
      cost_.assign(n, INFINITY);
      parent_.assign(n, -1);
    }
    open_.clear();
  }
  bool improves(size_t i, double g) const { return !(cost_[i] <= g); }
  double g(size_t i) const { return std::abs(cost_[i]); }
  int64_t parent(size_t i) const { return parent_[i]; }
  void prefetch(size_t i) const { __builtin_prefetch(cost_.data() + i); }
  // Records a better cost for i and queues it with priority f (the caller checked improves).
  void relax(size_t i, double g, int64_t parent, double f) {
    if (cost_[i] == INFINITY) touched_.push_back(static_cast<int64_t>(i));
    cost_[i] = g;
    parent_[i] = static_cast<int32_t>(parent);
    open_.push({f, static_cast<int64_t>(i)});
  }
  // Next open state with the lowest (priority, id), closed on the way out; -1 when none.
  int64_t pop() {
    while (!open_.empty()) {
      const int64_t i = open_.front().id;
      open_.pop_front();
      double& c = cost_[static_cast<size_t>(i)];
      if (!std::signbit(c)) {
        c = -c;
        return i;
      }
    }
    return -1;
  }
  std::vector<int64_t> trace_back(int64_t goal) const {
    std::vector<int64_t> chain;
    for (int64_t s = goal; s >= 0; s = parent(static_cast<size_t>(s))) chain.push_back(s);
    return {chain.rbegin(), chain.rend()};
  }

 private:
  std::vector<double> cost_;
  std::vector<int32_t> parent_;
  std::vector<int64_t> touched_;
  OpenList open_;
};

}  // namespace dronecine::plan
