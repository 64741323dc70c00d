#include "director/plan_workers.hpp"

namespace dronecine::director {

namespace {

// One worker's state between jobs: its planner workspaces (tau cache) and its tags, rebuilt
// when a job comes with another roadmap.
struct WorkerState {
  plan::Planner planner;
  std::shared_ptr<const roadmap::Roadmap> tagged_map;
  roadmap::Tags tags;
};

PlanOutcome plan_on_snapshot(WorkerState& ws, const PlanJob& job, const PlanSnapshot& snap) {
  PlanWorld w;
  w.scene = snap.scene.get();
  if (snap.map && snap.scene) {
    if (ws.tagged_map != snap.map) {
      ws.tags = roadmap::Tags(*snap.map);
      ws.tagged_map = snap.map;
    }
    // set_regions marks the tags dirty, so update re-tags for this snapshot's obstacles
    // even when their version number matches the previous job's.
    ws.tags.set_regions(snap.regions);
    ws.tags.update(*snap.map, snap.scene->obstacles());
    w.map = snap.map.get();
    w.overlay = &ws.tags;
    w.caller_regions = snap.caller_regions;
  }
  return run_plan(job, w, ws.planner);
}

}  // namespace

PlanWorkers::PlanWorkers(int threads) {
  for (int i = 0; i < threads; ++i) threads_.emplace_back([this] { run(); });
}

PlanWorkers::~PlanWorkers() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
    queue_.clear();
  }
  wake_.notify_all();
  for (auto& t : threads_) t.join();
}

bool PlanWorkers::submit(PlanJob job, PlanSnapshot snapshot) {
  bool replaced = false;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    for (auto& q : queue_)
      if (q.job.drone == job.drone) {
        q = Queued{std::move(job), std::move(snapshot)};
        replaced = true;
        break;
      }
    if (!replaced) queue_.push_back(Queued{std::move(job), std::move(snapshot)});
  }
  if (!replaced) wake_.notify_one();
  return replaced;
}

void PlanWorkers::take_finished(std::vector<PlanOutcome>& out) {
  const std::lock_guard<std::mutex> lock(mutex_);
  for (auto& o : finished_) out.push_back(std::move(o));
  finished_.clear();
}

void PlanWorkers::run() {
  WorkerState ws;
  for (;;) {
    Queued q;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
      if (stopping_) return;
      q = std::move(queue_.front());
      queue_.pop_front();
    }
    PlanOutcome o;
    try {
      o = plan_on_snapshot(ws, q.job, q.snapshot);
    } catch (const Error& e) {
      o.error = e.status();
      o.error_message = e.what();
    } catch (const std::exception& e) {
      o.error = Status::Internal;
      o.error_message = std::string("planning worker: ") + e.what();
    }
    o.drone = q.job.drone;
    o.ticket = q.job.ticket;
    o.start = q.job.start;
    o.framing = q.job.framing;
    if (o.error != Status::Ok) o.path.status = plan::PlanStatus::NoPath;
    const std::lock_guard<std::mutex> lock(mutex_);
    finished_.push_back(std::move(o));
  }
}

}  // namespace dronecine::director
