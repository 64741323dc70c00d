#include "coordinate/min_conflict.hpp"

#include <algorithm>
#include <limits>

namespace dronecine::coordinate {

double drone_conflicts(const AssignmentProblem& p, const std::vector<int>& a, int d) {
  double c = p.unary_conflict(d, a[d]);
  for (int o = 0; o < p.drone_count(); ++o)
    if (o != d) c += p.pair_conflict(d, a[d], o, a[o]);
  return c;
}

double total_conflicts(const AssignmentProblem& p, const std::vector<int>& a) {
  double c = 0;
  for (int d = 0; d < p.drone_count(); ++d) {
    c += p.unary_conflict(d, a[d]);
    for (int o = d + 1; o < p.drone_count(); ++o) c += p.pair_conflict(d, a[d], o, a[o]);
  }
  return c;
}

namespace {

int cheapest(const AssignmentProblem& p, int d) {
  int best = 0;
  for (int c = 1; c < p.candidate_count(d); ++c)
    if (p.cost(d, c) < p.cost(d, best)) best = c;
  return best;
}

// Conflicts drone d would have with candidate c, everyone else as assigned.
double conflicts_with(const AssignmentProblem& p, std::vector<int>& a, int d, int c) {
  const int keep = a[d];
  a[d] = c;
  const double v = drone_conflicts(p, a, d);
  a[d] = keep;
  return v;
}

}  // namespace

MinConflictResult min_conflict(const AssignmentProblem& p, std::vector<int> a, const std::vector<int>& allowed,
                               const MinConflictSettings& s) {
  const int n = p.drone_count();
  a.resize(n, -1);
  const std::vector<int> input = a;
  for (int d = 0; d < n; ++d)
    if (a[d] < 0 || a[d] >= p.candidate_count(d)) a[d] = cheapest(p, d);
  std::vector<int> movable;
  for (int d : allowed)
    if (d >= 0 && d < n && !p.fixed(d) && p.candidate_count(d) > 0) movable.push_back(d);
  std::sort(movable.begin(), movable.end());
  movable.erase(std::unique(movable.begin(), movable.end()), movable.end());

  MinConflictResult best{a, 0, total_conflicts(p, a), 0};
  std::vector<char> stuck(n, 0);  // drones that could not improve since the last change
  int it = 0;
  for (; it < s.max_iterations; ++it) {
    int pick = -1;
    double pick_c = 0, pick_cost = 0;
    for (int d : movable) {
      if (stuck[d]) continue;
      const double c = drone_conflicts(p, a, d);
      if (c <= 0) continue;
      const double cost = p.cost(d, a[d]);
      if (pick < 0 || c > pick_c || (c == pick_c && cost > pick_cost)) {
        pick = d;
        pick_c = c;
        pick_cost = cost;
      }
    }
    if (pick < 0) break;  // no conflicts left, or every conflicting drone is in a local minimum
    int choice = a[pick];
    const auto penalty = [&](int c) { return c == input[pick] ? 0.0 : s.switch_penalty; };
    double choice_v = pick_c + s.cost_weight * p.cost(pick, a[pick]) + penalty(a[pick]);
    for (int c = 0; c < p.candidate_count(pick); ++c) {
      const double v = conflicts_with(p, a, pick, c) + s.cost_weight * p.cost(pick, c) + penalty(c);
      if (v < choice_v - 1e-12) {
        choice = c;
        choice_v = v;
      }
    }
    if (choice == a[pick]) {
      stuck[pick] = 1;
      continue;
    }
    a[pick] = choice;
    std::fill(stuck.begin(), stuck.end(), 0);
    const double total = total_conflicts(p, a);
    if (total < best.conflicts - 1e-12) best = {a, it + 1, total, 0};
  }
  if (best.conflicts > total_conflicts(p, a) - 1e-12) best.assignment = a;  // prefer the latest on ties
  best.conflicts = total_conflicts(p, best.assignment);
  best.iterations = it;
  for (int d = 0; d < n; ++d) best.reassigned += best.assignment[d] != input[d];
  return best;
}

MinConflictResult min_conflict(const AssignmentProblem& p, std::vector<int> a, const MinConflictSettings& s) {
  std::vector<int> all(p.drone_count());
  for (int d = 0; d < p.drone_count(); ++d) all[d] = d;
  return min_conflict(p, std::move(a), all, s);
}

RepairResult local_repair(const AssignmentProblem& p, const std::vector<int>& assignment, const MinConflictSettings& s) {
  const int n = p.drone_count();
  RepairResult out;
  out.result.assignment = assignment;
  out.result.conflicts = total_conflicts(p, assignment);
  std::vector<char> in_list(n, 0);
  for (int d = 0; d < n; ++d)
    if (!p.fixed(d) && drone_conflicts(p, assignment, d) > 0) {
      in_list[d] = 1;
      out.repaired.push_back(d);
    }
  int movable = 0;
  for (int d = 0; d < n; ++d) movable += !p.fixed(d);
  std::vector<int> a = assignment;
  while (!out.repaired.empty()) {
    ++out.rounds;
    MinConflictResult r = min_conflict(p, a, out.repaired, s);
    a = r.assignment;
    // L': drones of L still in conflict; grow L with everyone they conflict with.
    std::vector<int> grow;
    for (int d : out.repaired) {
      if (drone_conflicts(p, a, d) <= 0) continue;
      for (int o = 0; o < n; ++o)
        if (o != d && !in_list[o] && !p.fixed(o) && p.pair_conflict(d, a[d], o, a[o]) > 0) grow.push_back(o);
    }
    std::sort(grow.begin(), grow.end());
    grow.erase(std::unique(grow.begin(), grow.end()), grow.end());
    const bool done = total_conflicts(p, a) <= 0 || static_cast<int>(out.repaired.size()) >= movable || grow.empty();
    if (done) break;
    for (int d : grow) {
      in_list[d] = 1;
      out.repaired.push_back(d);
    }
  }
  out.result.assignment = a;
  out.result.conflicts = total_conflicts(p, a);
  out.result.reassigned = 0;
  for (int d = 0; d < n; ++d) out.result.reassigned += a[d] != assignment[d];
  return out;
}

}  // namespace dronecine::coordinate
