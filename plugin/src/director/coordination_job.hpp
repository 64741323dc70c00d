#pragma once
// One coordination of the director's slaves (paper section 7), cut from the director like a
// PlanJob: the drones, the master's targets and the scene as they were when it was asked for.
// run_coordination builds the CoordinationProblem (every slave's framing instances against the
// master's frustum: the costly part) and assigns framings by min-conflict or local repair. The
// same function runs inside dc_step (synchronous) and on a planning worker (asynchronous),
// where the director applies the outcome in the first step after it landed.
#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "common/slot_map.hpp"
#include "coordinate/coordinator.hpp"
#include "framing/framing_library.hpp"
#include "scene/scene.hpp"

namespace dronecine::director {

struct CoordJob {
  uint64_t ticket = 0;  // the director's latest coordination request; an older outcome is dropped
  std::vector<common::SlotId> ids;  // the drones of `drones`, same order
  std::vector<coordinate::CoordDrone> drones;
  std::array<coordinate::TargetPose, 2> targets;
  int target_count = 2;
  std::shared_ptr<const framing::FramingLibrary> library;
  const scene::Scene* scene = nullptr;  // null: no scene
  std::shared_ptr<const scene::Scene> scene_owner;  // a worker's snapshot of it (asynchronous)
  coordinate::CoordinationSettings settings;
  // The last problem applied, built on the same library: when the targets only moved together
  // since, the new problem is it moved along (CoordinationProblem::moved), not rebuilt.
  std::shared_ptr<const coordinate::CoordinationProblem> previous;
};

struct CoordOutcome {
  uint64_t ticket = 0;
  std::vector<common::SlotId> ids;
  std::shared_ptr<const coordinate::CoordinationProblem> problem;
  bool moved = false;  // problem was the job's previous one moved along, not rebuilt
  std::vector<int> assignment;
  int reassigned = 0;
  bool full_assignment = false;  // min-conflict from unassigned slaves, not a local repair
  double ms = 0;                 // time it took, wherever it ran
  Status error = Status::Ok;     // a worker's coordination that threw: status and sentence
  std::string error_message;
};

CoordOutcome run_coordination(const CoordJob& job);

}  // namespace dronecine::director
