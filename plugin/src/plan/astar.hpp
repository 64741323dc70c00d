#pragma once
// A* over an implicit graph with stamped per-search arrays, so a search allocates nothing once
// the workspace has grown to the graph size. With a consistent heuristic the first time a
// goal is popped its cost is optimal; with h = 0 this is Dijkstra.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <queue>
#include <utility>
#include <vector>

namespace dronecine::plan {

// The open list: a 4-ary min-heap on (priority, state id). Pops come out in exactly the
// (priority, id) order std::priority_queue of pairs gave, so expansions and tie-breaks are
// unchanged, with half the levels to sift through (the pop was a quarter of a tau search).
// Stale entries are the caller's to skip (lazy deletion).
class OpenList {
 public:
  struct Item {
    double f;
    int64_t id;
    bool operator<(const Item& o) const { return f < o.f || (f == o.f && id < o.id); }
  };
  bool empty() const { return heap_.empty(); }
  void clear() { heap_.clear(); }
  const Item& front() const { return heap_.front(); }
  void push(Item it) {
    size_t k = heap_.size();
    heap_.push_back(it);
    while (k > 0) {
      const size_t up = (k - 1) / 4;
      if (!(it < heap_[up])) break;
      heap_[k] = heap_[up];
      k = up;
    }
    heap_[k] = it;
  }
  void pop_front() {
    const Item last = heap_.back();
    heap_.pop_back();
    const size_t n = heap_.size();
    if (n == 0) return;
    size_t k = 0;
    for (;;) {
      const size_t c = 4 * k + 1;
      if (c >= n) break;
      size_t best = c;
      const size_t end = std::min(c + 4, n);
      for (size_t j = c + 1; j < end; ++j)
        if (heap_[j] < heap_[best]) best = j;
      if (!(heap_[best] < last)) break;
      heap_[k] = heap_[best];
      k = best;
    }
    heap_[k] = last;
  }

 private:
  std::vector<Item> heap_;
};

// Search states over a vector of Records (each with g, parent and mark = stamp << 1 | closed),
// a stamp that makes reset O(1) and the open list. SearchSpace is the plain one; a planner may
// keep more per state in its Record (framing_space.hpp). Records survive reset: what else they
// cache stays for the planner to validate.
template <typename Record>
class StampedStates {
 public:
  void reset(size_t n) {
    if (state_.size() < n) {
      state_.resize(n);
      for (Record& s : state_) s.mark = 0;
      stamp_ = 0;
    }
    if (++stamp_ >= (1u << 31)) {
      for (Record& s : state_) s.mark = 0;
      stamp_ = 1;
    }
    heap_.clear();
  }
  bool seen(size_t i) const { return (state_[i].mark >> 1) == stamp_; }
  double g(size_t i) const { return seen(i) ? state_[i].g : INFINITY; }
  int64_t parent(size_t i) const { return state_[i].parent; }
  bool closed(size_t i) const { return state_[i].mark == (stamp_ << 1 | 1u); }

  // True when relax(i, g, ...) would record g: i is new, or open with a higher cost.
  bool improves(size_t i, double g) const {
    const Record& s = state_[i];
    return !((s.mark >> 1) == stamp_ && ((s.mark & 1u) || s.g <= g));
  }
  // Records a better cost for i and queues it with priority f.
  bool relax(size_t i, double g, int64_t parent, double f) {
    if (!improves(i, g)) return false;
    Record& s = state_[i];
    if ((s.mark >> 1) != stamp_) s.mark = stamp_ << 1;
    s.g = g;
    s.parent = static_cast<int32_t>(parent);
    heap_.push({f, static_cast<int64_t>(i)});
    return true;
  }
  // A hint that state i is about to be read: a search that knows its successors can have
  // their records fetched in parallel instead of one cache miss after the other.
  void prefetch(size_t i) const { __builtin_prefetch(state_.data() + i); }
  // Next open node with the lowest priority, or -1 when the open list is empty.
  int64_t pop() {
    while (!heap_.empty()) {
      const int64_t i = heap_.front().id;
      heap_.pop_front();
      if (!(state_[i].mark & 1u)) {
        state_[i].mark |= 1u;
        return i;
      }
    }
    return -1;
  }

 protected:
  std::vector<Record> state_;
  uint32_t stamp_ = 0;
  OpenList heap_;
};

// One 16-byte record per state, so a relaxation touches one cache line instead of four
// arrays, and four states share a line (a sketch's virtual nodes (n, m..m+W) lie side by
// side). State ids fit 31 bits: the sketch planner caps virtual nodes at 64 M.
struct SearchRecord {
  double g = 0;
  int32_t parent = -1;
  uint32_t mark = 0;  // stamp << 1 | closed
};
using SearchSpace = StampedStates<SearchRecord>;

struct SearchOutcome {
  int64_t goal = -1;  // the goal state reached, -1 if none
  bool timeout = false;
  int64_t expansions = 0;
};

// expand(u, relax) calls relax(v, edge_cost) for each successor; priority(v, g) orders the
// open list for state v reached with cost g: g + h(v) for A*, g for Dijkstra, and the
// sketch planner's own potential.
// Space: SearchSpace, or a planner's own states with its interface (framing_space.hpp).
template <typename Space, typename IsGoal, typename Expand, typename Priority>
SearchOutcome best_first(Space& ws, const std::vector<std::pair<int64_t, double>>& sources, IsGoal&& is_goal,
                         Expand&& expand, Priority&& priority, int64_t max_expansions) {
  SearchOutcome out;
  for (const auto& [s, g] : sources) ws.relax(s, g, -1, priority(s, g));
  for (int64_t u = ws.pop(); u >= 0; u = ws.pop()) {
    if (is_goal(u)) {
      out.goal = u;
      return out;
    }
    if (++out.expansions > max_expansions) {
      out.timeout = true;
      return out;
    }
    const double gu = ws.g(u);
    expand(u, [&](int64_t v, double cost) {
      const double gv = gu + cost;
      // The priority (for A*, the heuristic) only for relaxations that are recorded.
      if (ws.improves(v, gv)) ws.relax(v, gv, u, priority(v, gv));
    });
  }
  return out;
}

// A* proper: h(v) must be admissible for the first goal popped to be optimal.
template <typename Space, typename IsGoal, typename Expand, typename Heuristic>
SearchOutcome astar(Space& ws, const std::vector<std::pair<int64_t, double>>& sources, IsGoal&& is_goal,
                    Expand&& expand, Heuristic&& h, int64_t max_expansions) {
  return best_first(ws, sources, is_goal, expand, [&](int64_t v, double g) { return g + h(v); }, max_expansions);
}

// State ids from a goal back to its source.
template <typename Space>
std::vector<int64_t> trace_back(const Space& ws, int64_t goal) {
  std::vector<int64_t> chain;
  for (int64_t s = goal; s >= 0; s = ws.parent(s)) chain.push_back(s);
  return {chain.rbegin(), chain.rend()};
}

}  // namespace dronecine::plan
