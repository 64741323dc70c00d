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

class SearchSpace {
 public:
  void reset(size_t n) {
    if (state_.size() < n) {
      state_.assign(n, State{});
      stamp_ = 0;
    }
    if (++stamp_ == 0) {
      for (State& s : state_) s.mark = 0;
      stamp_ = 1;
    }
    heap_ = {};
  }
  bool seen(size_t i) const { return state_[i].mark == stamp_; }
  double g(size_t i) const { return seen(i) ? state_[i].g : INFINITY; }
  int64_t parent(size_t i) const { return state_[i].parent; }
  bool closed(size_t i) const { return seen(i) && state_[i].closed; }

  // True when relax(i, g, ...) would record g: i is new, or open with a higher cost.
  bool improves(size_t i, double g) const {
    const State& s = state_[i];
    return !(s.mark == stamp_ && (s.closed || s.g <= g));
  }
  // Records a better cost for i and queues it with priority f.
  bool relax(size_t i, double g, int64_t parent, double f) {
    if (!improves(i, g)) return false;
    State& s = state_[i];
    if (s.mark != stamp_) {
      s.mark = stamp_;
      s.closed = 0;
    }
    s.g = g;
    s.parent = parent;
    heap_.push({f, static_cast<int64_t>(i)});
    return true;
  }
  // Next open node with the lowest priority, or -1 when the open list is empty.
  int64_t pop() {
    while (!heap_.empty()) {
      const int64_t i = heap_.top().second;
      heap_.pop();
      if (!state_[i].closed) {
        state_[i].closed = 1;
        return i;
      }
    }
    return -1;
  }

 private:
  using Item = std::pair<double, int64_t>;
  // One record per state, so a relaxation touches one cache line instead of four arrays.
  struct State {
    double g = 0;
    int64_t parent = -1;
    uint32_t mark = 0;
    uint8_t closed = 0;
  };
  std::vector<State> state_;
  uint32_t stamp_ = 0;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> heap_;
};

struct SearchOutcome {
  int64_t goal = -1;  // the goal state reached, -1 if none
  bool timeout = false;
  int64_t expansions = 0;
};

// expand(u, relax) calls relax(v, edge_cost) for each successor; priority(v, g) orders the
// open list for state v reached with cost g: g + h(v) for A*, g for Dijkstra, and the
// sketch planner's own potential.
template <typename IsGoal, typename Expand, typename Priority>
SearchOutcome best_first(SearchSpace& ws, const std::vector<std::pair<int64_t, double>>& sources, IsGoal&& is_goal,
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
template <typename IsGoal, typename Expand, typename Heuristic>
SearchOutcome astar(SearchSpace& ws, const std::vector<std::pair<int64_t, double>>& sources, IsGoal&& is_goal,
                    Expand&& expand, Heuristic&& h, int64_t max_expansions) {
  return best_first(ws, sources, is_goal, expand, [&](int64_t v, double g) { return g + h(v); }, max_expansions);
}

// State ids from a goal back to its source.
inline std::vector<int64_t> trace_back(const SearchSpace& ws, int64_t goal) {
  std::vector<int64_t> chain;
  for (int64_t s = goal; s >= 0; s = ws.parent(s)) chain.push_back(s);
  return {chain.rbegin(), chain.rend()};
}

}  // namespace dronecine::plan
