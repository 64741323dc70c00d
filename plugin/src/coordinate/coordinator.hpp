#pragma once
// Coordinating several drones (paper section 7): the master is flown by the user; each slave
// gets a framing from the library whose instance avoids the master's frustum (hard), keeps
// its distance from every drone (hard), stays out of the scene (hard) and, when it can,
// avoids seeing other drones and duplicating their view angle (soft).
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "coordinate/framing_instance.hpp"
#include "coordinate/min_conflict.hpp"
#include "framing/framing_library.hpp"
#include "geometry/camera.hpp"

namespace dronecine::scene {
class Scene;
}

namespace dronecine::coordinate {

struct CoordinationSettings {
  // Drones closer than this disturb each other's air flow (ground effect, downwash): hard.
  double min_drone_distance = 1.5;
  // Two views whose directions to the targets differ by less than this look alike: soft.
  double min_view_angle = 20.0 * geometry::kPi / 180;
  // Slaves keep out of a frustum this much wider than the master's on every side (radians),
  // so the master's own small motions do not bring a waiting slave into the shot.
  double master_view_margin = 12.0 * geometry::kPi / 180;
  // A slave may also stand by where it is, framing nothing: worth this many soft conflicts,
  // so it is chosen only when every framing would break a hard constraint.
  double standby_penalty = 3.0;
  double hard_weight = 1000;  // one hard conflict outweighs any number of soft ones in practice
  double soft_weight = 1;
  // Path costs are divided by this before entering min-conflict (metres): 10 m of detour
  // weigh as much as cost_weight soft conflicts.
  double cost_scale = 10.0;
  MinConflictSettings search;
};

struct CoordDrone {
  Vec3 position = Vec3::Zero();
  geometry::DroneModel model;
  double radius = 0.35;
  bool master = false;
  geometry::DroneConfig master_pose;  // master only: its current configuration (frustum)
  int framing = -1;                   // slaves: assigned library index, -1 none
  std::vector<int> excluded;          // slaves: framings known unreachable (treated as hard)
  bool standing_by = false;           // slaves: assigned to stand by (framing -1); false + -1: unassigned
};

// Cost of flying from a drone's position to a destination: the roadmap path length in the
// director, Euclidean distance by default. Return infinity when there is no path.
using PathCost = std::function<double(int drone, const Vec3& from, const Vec3& to)>;

// One candidate of one drone, precomputed once per (re)assignment.
struct Candidate {
  int framing = -1;  // library index; -1: the master's own pose, or a slave standing by
  Vec3 destination = Vec3::Zero();
  geometry::DroneConfig pose;  // feasible orientation at the destination
  geometry::Frustum frustum;
  Vec3 view_dir = Vec3::Zero();  // unit, destination towards the framed targets
  Visibility in_master_view = Visibility::NotVisible;
  bool valid = true;        // false: the instance could not be placed (degenerate targets ...)
  bool collides = false;    // destination inside scene geometry or outside the bounds
  double cost = 0;          // path cost, metres
  // Slaves with a master: the region's samples (world frame) and the u the destination was
  // placed at, so CoordinationProblem::moved can carry the candidate over.
  std::shared_ptr<const RegionSamples> samples;
  Vec3 u = Vec3::Constant(0.5);
  double pose_error = 0;  // mean screen error of pose (what a warm start needs)
};

// The master's camera widened by `margin` radians on every side (horizontal and vertical).
geometry::CameraModel widened(const geometry::CameraModel& cam, double margin);

enum class ConflictKind : int { Collision = 0, Visibility = 1, Angle = 2 };
struct Conflict {
  ConflictKind kind;
  bool hard;
  int a, b;  // drone indices; b = -1 for drone-scene conflicts
};

class CoordinationProblem : public AssignmentProblem {
 public:
  CoordinationProblem(const framing::FramingLibrary& library, std::vector<CoordDrone> drones,
                      const std::array<TargetPose, 2>& targets, int target_count, const scene::Scene* scene,
                      const PathCost& cost, const CoordinationSettings& settings);

  // The problem for the same drones (same count, order, roles, models and radii; positions,
  // master pose, framings and exclusions may differ) with both targets moved by the same
  // vector and not turned since `prev` was built: what a frame of walking actors is. Every
  // slave's region is prev's moved by that vector, so its samples are tested against the
  // master's frustum as it is now without mapping the DTS again, and where the free part's
  // centre did not move the destination moves with the targets and keeps its orientation
  // (the same relative geometry); where it moved, the orientation is solved warm from the
  // old pose (the full search when the warm one is refused). The stand-by and master
  // candidates are made as the constructor makes them. The same problem as the constructor's
  // up to the rounding of the translation, except where the orientation solver has two
  // equally good poses (mirror images) and a rebuild picks the other one (tests compare
  // them, ties counted). nullopt when prev does not apply
  // (other drones or library, targets moved apart by more than kRigidTolerance, or turned):
  // build it anew then.
  static std::optional<CoordinationProblem> moved(const CoordinationProblem& prev, const framing::FramingLibrary& library,
                                                  std::vector<CoordDrone> drones, const std::array<TargetPose, 2>& targets,
                                                  int target_count, const scene::Scene* scene, const PathCost& cost,
                                                  const CoordinationSettings& settings);
  // Metres the two targets' displacements may differ by and still count as one translation.
  static constexpr double kRigidTolerance = 1e-9;

  int drone_count() const override { return static_cast<int>(drones_.size()); }
  int candidate_count(int d) const override { return static_cast<int>(candidates_[d].size()); }
  bool fixed(int d) const override { return drones_[d].master; }
  double pair_conflict(int a, int ca, int b, int cb) const override;
  double unary_conflict(int a, int ca) const override;
  double cost(int a, int ca) const override;

  const Candidate& candidate(int d, int c) const { return candidates_[d][c]; }
  // Index of a library framing among drone d's candidates, or -1.
  int candidate_of_framing(int d, int framing) const;
  // Current assignment from CoordDrone::framing (-1 where unassigned or not a candidate).
  std::vector<int> current_assignment() const;
  // Every conflict of an assignment, each pair once, for reports and tests.
  std::vector<Conflict> conflicts(const std::vector<int>& assignment) const;

 private:
  CoordinationProblem() = default;
  void set_master();
  void add_candidates(int d, const framing::FramingLibrary& library, const std::array<TargetPose, 2>& targets,
                      int target_count, const scene::Scene* scene, const PathCost& cost);
  void add_master(int d, const Vec3& mid);
  void add_standby(int d, const Vec3& mid, const scene::Scene* scene, const PathCost& cost);
  // Destination at c.u, feasible orientation, frustum and view direction of a framing candidate.
  // warm: the candidate's pose a frame ago, when its destination moved only a little.
  void place(Candidate& c, const FramingInstance& inst, const framing::Framing& fr, const std::array<TargetPose, 2>& targets,
             const CoordDrone& drone, const Candidate* warm = nullptr) const;
  void finish(Candidate& c, int d, const scene::Scene* scene, const PathCost& cost) const;
  std::vector<Conflict> pair_conflicts(int a, int ca, int b, int cb) const;

  std::vector<CoordDrone> drones_;
  std::vector<std::vector<Candidate>> candidates_;
  const framing::FramingLibrary* library_ = nullptr;
  std::array<TargetPose, 2> targets_;
  int target_count_ = 0;
  CoordinationSettings s_;
  int master_ = -1;
  geometry::Frustum master_frustum_;
};

}  // namespace dronecine::coordinate
