#pragma once
// The director's planning threads (DESIGN.md: dc_step never waits for planning). A job runs
// on a snapshot: the scene copied (static parts shared, they are immutable; obstacles
// copied), the roadmap kept alive by a shared pointer, the drone's regions by value, and
// the worker's own tags and planner workspaces. So nothing a worker reads is written by
// the engine thread while it plans.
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
  std::vector<roadmap::ConvexRegion> regions;    // what the drone plans around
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
