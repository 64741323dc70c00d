#pragma once
// Min-conflict local search (Minton et al. 1990) and local repair (section 7.3, 7.4) over an
// abstract assignment problem: each drone takes one of its candidate framings; conflicts
// are evaluated pairwise and per drone. Deterministic: ties break on the lower index.
#include <functional>
#include <vector>

namespace dronecine::coordinate {

class AssignmentProblem {
 public:
  virtual ~AssignmentProblem() = default;
  virtual int drone_count() const = 0;
  virtual int candidate_count(int drone) const = 0;
  // Drones whose assignment must not change (the master).
  virtual bool fixed(int drone) const = 0;
  // Weighted conflicts between drones a and b under their candidates ca, cb (0: none).
  virtual double pair_conflict(int a, int ca, int b, int cb) const = 0;
  // Weighted conflicts of drone a alone with candidate ca (scene collision ...).
  virtual double unary_conflict(int a, int ca) const = 0;
  // Cost of moving drone a to candidate ca (path length in the roadmap, normalised).
  virtual double cost(int a, int ca) const = 0;
};

struct MinConflictSettings {
  int max_iterations = 200;  // each moves one drone; the paper's search is anytime
  // The paper minimises c(d) + f(d, s): conflicts plus the move cost. Costs are scaled so a
  // soft conflict (weight 1) outweighs cost_weight * cost.
  double cost_weight = 0.05;
  // Added to every candidate other than the drone's input one: changes of framing must buy
  // at least this much (in soft-conflict units), so equal options do not flip-flop per frame.
  double switch_penalty = 0.5;
};

struct MinConflictResult {
  std::vector<int> assignment;
  int iterations = 0;
  double conflicts = 0;  // total weighted conflicts of the returned assignment (pairs counted once)
  int reassigned = 0;    // drones whose candidate differs from the input assignment
};

// Conflicts of drone d with everyone else under `assignment`.
double drone_conflicts(const AssignmentProblem& p, const std::vector<int>& assignment, int d);
double total_conflicts(const AssignmentProblem& p, const std::vector<int>& assignment);

// From `assignment` (candidate per drone; -1 = unassigned gets its cheapest candidate first),
// repeatedly take the movable drone in `allowed` with most conflicts (ties: higher cost, then
// lower index) and give it the candidate minimising conflicts + cost_weight * cost. Stops with
// no conflicts left among `allowed`, in a local minimum, or after max_iterations; returns the
// best assignment seen.
MinConflictResult min_conflict(const AssignmentProblem& p, std::vector<int> assignment, const std::vector<int>& allowed,
                               const MinConflictSettings& s = {});
// All movable drones.
MinConflictResult min_conflict(const AssignmentProblem& p, std::vector<int> assignment, const MinConflictSettings& s = {});

struct RepairResult {
  MinConflictResult result;
  std::vector<int> repaired;  // drones min-conflict was allowed to change, in order added
  int rounds = 0;
};

// Local repair (section 7.4): L = movable drones in conflict; min-conflict on L; L' = those
// still in conflict; add every drone in conflict with a member of L' to L; repeat until no
// conflict remains or L holds every movable drone.
RepairResult local_repair(const AssignmentProblem& p, const std::vector<int>& assignment, const MinConflictSettings& s = {});

}  // namespace dronecine::coordinate
