#pragma once
// The director's planning threads (DESIGN.md: dc_step never waits for planning). A job runs
// on a snapshot taken when it was asked for: the scene copied (static parts shared, they are
// immutable; obstacles copied), the roadmap kept alive by a shared pointer, and the regions of
// the director's overlay for that drone by value (the caller's, the other drones', the
// master's shot, the obstacles' sweeps), which the worker tags on its own Tags with its own
// planner workspaces. So nothing a worker reads is written by the engine thread while it
// plans, and nothing it writes is read there until the result is handed over.
#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "director/plan_job.hpp"

namespace dronecine::director {

struct PlanSnapshot {
  std::shared_ptr<const scene::Scene> scene;     // null: no scene
  std::shared_ptr<const roadmap::Roadmap> map;   // null: no roadmap
  std::vector<roadmap::ConvexRegion> regions;    // the overlay's regions: what the drone plans around
  size_t caller_regions = 0;                     // the first ones are the caller's (never dropped)
};

class PlanWorkers {
 public:
  explicit PlanWorkers(int threads);
  // Queued jobs are dropped; jobs already running finish first (neither A* nor Ipopt can be
  // interrupted), then the threads are joined.
  ~PlanWorkers();
  PlanWorkers(const PlanWorkers&) = delete;
  PlanWorkers& operator=(const PlanWorkers&) = delete;

  // Queues a job. A queued job of the same drone that has not started yet is replaced
  // (returns true): only the newest request of a drone is worth planning.
  bool submit(PlanJob job, PlanSnapshot snapshot);
  // Moves the plans finished since the last call to the end of out.
  void take_finished(std::vector<PlanOutcome>& out);
  int threads() const { return static_cast<int>(threads_.size()); }

 private:
  struct Queued {
    PlanJob job;
    PlanSnapshot snapshot;
  };
  void run();

  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<Queued> queue_;
  std::vector<PlanOutcome> finished_;
  bool stopping_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace dronecine::director
