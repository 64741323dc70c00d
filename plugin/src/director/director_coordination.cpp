// The coordinator inside the director (paper section 7): slaves around the master's targets.
#include <chrono>

#include "director/director.hpp"

namespace dronecine::director {

CoordOutcome run_coordination(const CoordJob& job) {
  const auto t0 = std::chrono::steady_clock::now();
  CoordOutcome o;
  o.ticket = job.ticket;
  o.ids = job.ids;
  std::optional<coordinate::CoordinationProblem> moved;
  if (job.previous)
    moved = coordinate::CoordinationProblem::moved(*job.previous, *job.library, job.drones, job.targets, job.target_count,
                                                   job.scene, coordinate::PathCost{}, job.settings);
  o.moved = moved.has_value();
  o.problem = moved ? std::make_shared<const coordinate::CoordinationProblem>(std::move(*moved))
                    : std::make_shared<const coordinate::CoordinationProblem>(*job.library, job.drones, job.targets, job.target_count,
                                                                              job.scene, coordinate::PathCost{}, job.settings);
  const auto& problem = *o.problem;
  std::vector<int> assignment = problem.current_assignment();
  bool unassigned = false;
  for (size_t i = 0; i < job.drones.size(); ++i) unassigned |= !job.drones[i].master && assignment[i] < 0;
  if (unassigned) {
    auto r = coordinate::min_conflict(problem, assignment, job.settings.search);
    o.reassigned = r.reassigned;
    o.full_assignment = true;
    o.assignment = std::move(r.assignment);
  } else {
    auto r = coordinate::local_repair(problem, assignment, job.settings.search);
    o.reassigned = r.result.reassigned;
    o.assignment = std::move(r.result.assignment);
  }
  o.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return o;
}

std::optional<roadmap::ConvexRegion> Director::master_frustum_region() const {
  const Id m = master();
  if (m.index == 0 || !library_ || drones_.count() < 2) return std::nullopt;
  const Drone& d = drones_.get(m);
  geometry::DroneConfig q;
  q.position = d.state.position;
  q.yaw = d.state.yaw;
  q.tilt = d.state.tilt;
  geometry::CameraModel cam = coordinate::widened(d.spec.model.camera, coord_settings_.master_view_margin);
  // The shot matters as far as the scene goes; beyond, tagging would only block the map.
  cam.far_clip = std::min(cam.far_clip, settings_.frustum_far_clip);
  const auto f = geometry::make_frustum(cam, q);
  roadmap::ConvexRegion r;
  // Frustum planes are inward (n.p + d >= 0); roadmap regions are n.p <= offset.
  for (const auto& p : f.planes) r.planes.push_back({-p.n, p.d});
  return r;
}

std::vector<coordinate::CoordDrone> Director::coordination_drones(std::vector<Id>& ids) const {
  std::vector<coordinate::CoordDrone> cds;
  drones_.for_each([&](Id id, const Drone& d) {
    coordinate::CoordDrone c;
    c.position = d.state.position;
    c.model = d.spec.model;
    c.radius = d.spec.radius;
    c.master = d.spec.role == Role::Master;
    c.master_pose.position = d.state.position;
    c.master_pose.yaw = d.state.yaw;
    c.master_pose.tilt = d.state.tilt;
    c.framing = d.out.framing;
    for (const auto& [f, left] : d.excluded_framings) c.excluded.push_back(f);
    c.standing_by = d.standing_by;
    ids.push_back(id);
    cds.push_back(c);
  });
  return cds;
}

bool Director::coordination_unchanged(const std::vector<Id>& ids, const std::vector<coordinate::CoordDrone>& cds,
                                      const Drone& master) {
  // What the assignment depends on: targets, master pose, drone set, slave states.
  std::vector<double> key;
  for (size_t i = 0; i < cds.size(); ++i) {
    const Drone& d = drones_.get(ids[i]);
    key.insert(key.end(), {static_cast<double>(ids[i].index), static_cast<double>(d.out.framing),
                           d.standing_by ? 1.0 : 0.0, static_cast<double>(d.excluded_framings.size()), cds[i].master ? 1.0 : 0.0});
    if (cds[i].master) key.insert(key.end(), {d.state.position.x(), d.state.position.y(), d.state.position.z(), d.state.yaw, d.state.tilt});
  }
  for (int i = 0; i < master.view.target_count; ++i) {
    const Vec3& p = targets_.get(master.view.targets[i]).position;
    key.insert(key.end(), {p.x(), p.y(), p.z()});
  }
  bool same = key.size() == coord_key_.size();
  for (size_t i = 0; same && i < key.size(); ++i) same = std::abs(key[i] - coord_key_[i]) <= settings_.coordination_tolerance;
  if (!same) coord_key_ = std::move(key);
  return same;
}

void Director::record_conflicts(const coordinate::CoordinationProblem& problem, const std::vector<int>& assignment,
                                const std::vector<Id>& ids) {
  std::vector<int> hard(ids.size(), 0), soft(ids.size(), 0);
  coord_stats_.hard_conflicts = coord_stats_.soft_conflicts = 0;
  for (const auto& c : problem.conflicts(assignment)) {
    (c.hard ? coord_stats_.hard_conflicts : coord_stats_.soft_conflicts)++;
    for (int who : {c.a, c.b})
      if (who >= 0) (c.hard ? hard : soft)[who]++;
  }
  for (size_t i = 0; i < ids.size(); ++i) {
    Drone& d = drones_.get(ids[i]);
    d.out.hard_conflicts = hard[i];
    d.out.soft_conflicts = soft[i];
  }
}

// Standing by out of the master's shot: fly there looking at the master's targets.
void Director::stand_by_outside(Drone& d, const coordinate::Candidate& cand, const Drone& master, bool changed) {
  const int count = master.view.target_count;
  d.view.target_count = count;
  d.view.targets[0] = master.view.targets[0];
  d.view.targets[1] = master.view.targets[count == 2 ? 1 : 0];
  d.view.screen[0] = count == 2 ? Vec2(-settings_.standby_screen_x, 0) : Vec2(0, settings_.single_target_screen_y);
  d.view.screen[1] = Vec2(settings_.standby_screen_x, 0);
  const bool moved = !d.assigned_viewpoint || (*d.assigned_viewpoint - cand.destination).norm() > settings_.replan_distance;
  d.assigned_viewpoint = cand.destination;
  d.frames_targets = true;
  if (changed || moved || d.mode != Mode::Framing) {
    d.mode = Mode::Framing;
    d.needs_plan = true;
  }
}

// Standing by where it is: every framing would put it in the shot or in someone's way.
void Director::stand_by_here(Drone& d, bool changed) {
  if (!changed && d.mode == Mode::Idle) return;
  d.mode = Mode::Idle;
  d.hold = d.state.position;
  d.assigned_viewpoint.reset();
  d.follower.reset();
  d.curve.reset();
  d.path = {};
  d.pending_ticket = 0;  // a plan still running for the old framing is dropped when it lands
}

void Director::take_framing(Drone& d, const coordinate::Candidate& cand, const Drone& master, bool changed) {
  const int count = master.view.target_count;
  const framing::Framing& f = library_->framings[cand.framing];
  d.view.target_count = f.target_count;
  d.view.targets[0] = master.view.targets[f.target_count == 1 ? f.subject : 0];
  d.view.targets[1] = master.view.targets[count == 2 ? 1 : 0];
  if (f.target_count == 2) {
    const double x = std::min(settings_.max_screen_x,
                              std::tan(0.5 * f.alpha.centre()) / geometry::tan_half_fov_h(d.spec.model.camera));
    d.view.screen[0] = Vec2(-x, 0);
    d.view.screen[1] = Vec2(x, 0);
  } else {
    d.view.screen[0] = Vec2(0, settings_.single_target_screen_y);
  }
  d.assigned_viewpoint = cand.destination;
  d.frames_targets = true;
  if (changed || d.mode != Mode::Framing) {
    d.mode = Mode::Framing;
    d.needs_plan = true;
  }
}

void Director::apply_assignment(const coordinate::CoordinationProblem& problem, const std::vector<int>& assignment,
                                const std::vector<Id>& ids, const Drone& master) {
  for (size_t i = 0; i < ids.size(); ++i) {
    if (problem.fixed(static_cast<int>(i))) continue;
    Drone& d = drones_.get(ids[i]);
    const coordinate::Candidate& cand = problem.candidate(static_cast<int>(i), assignment[i]);
    const bool changed = d.out.framing != cand.framing || d.standing_by != (cand.framing < 0);
    d.out.framing = cand.framing;
    d.standing_by = cand.framing < 0;
    if (cand.framing >= 0) take_framing(d, cand, master, changed);
    else if ((cand.destination - d.state.position).norm() > settings_.end_capture) stand_by_outside(d, cand, master, changed);
    else stand_by_here(d, changed);
  }
}

void Director::apply_coordination(const CoordOutcome& o, const Drone& master) {
  if (o.full_assignment) ++coord_stats_.assignments;
  else if (o.reassigned > 0) ++coord_stats_.repairs;
  coord_stats_.last_reassigned = o.reassigned;
  if (o.moved) ++coord_stats_.moved;
  record_conflicts(*o.problem, o.assignment, o.ids);
  apply_assignment(*o.problem, o.assignment, o.ids, master);
  coord_problem_ = o.problem;
  coord_problem_library_ = library_;
}

void Director::coordinate_slaves(const World& w) {
  coord_stats_.active = false;
  const Id m = master();
  if (!library_ || m.index == 0) return;
  const Drone& master = drones_.get(m);
  if (!master.frames_targets || master.mode == Mode::Idle) return;
  // The master's two targets at one point have no framings around them: the slaves keep theirs.
  if (framed_targets_coincide(master)) return;
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<Id> ids;
  std::vector<coordinate::CoordDrone> cds = coordination_drones(ids);
  if (cds.size() < 2) return;
  coord_stats_.active = true;
  // An outcome from a worker changes the slaves' framings, which the next one starts from.
  if (!settings_.synchronous && take_landed_coordination(ids, m, master)) {
    ids.clear();
    cds = coordination_drones(ids);
  }
  // One coordination in flight at a time: were each step to overtake the last, a coordination
  // slower than a frame would never land and the slaves would keep their old framings for good.
  if (!settings_.synchronous && coord_ticket_ != 0) {
    coord_stats_.last_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return;
  }
  // Nothing the assignment depends on moved: keep it and spare the rebuild of every framing instance.
  if (coordination_unchanged(ids, cds, master)) {
    coord_stats_.last_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return;
  }
  CoordJob job;
  job.ticket = ++coord_tickets_;
  job.ids = std::move(ids);
  job.drones = cds;
  const int count = master.view.target_count;
  for (int i = 0; i < count; ++i) {
    const Target& t = targets_.get(master.view.targets[i]);
    job.targets[i] = {t.position, t.yaw};
  }
  if (count == 1) job.targets[1] = job.targets[0];
  job.target_count = count;
  job.library = library_;
  job.settings = coord_settings_;
  if (coord_problem_ && coord_problem_library_ == library_) job.previous = coord_problem_;
  if (settings_.synchronous) {
    job.scene = w.scene;
    const CoordOutcome o = run_coordination(job);
    apply_coordination(o, master);
  } else {
    // The rebuild of every slave's framing instances leaves the engine thread: the slaves keep
    // their framings (and the safety layer guards them) until the outcome lands.
    if (w.scene) {
      job.scene_owner = std::make_shared<const scene::Scene>(*w.scene);
      job.scene = job.scene_owner.get();
    }
    coord_ticket_ = job.ticket;
    coord_master_ = m;
    workers().submit(std::move(job));
  }
  coord_stats_.last_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

bool Director::take_landed_coordination(const std::vector<Id>& ids, Id m, const Drone& master) {
  bool applied = false;
  for (auto& o : received_coord_) {
    if (o.ticket != coord_ticket_) continue;  // overtaken by a newer coordination
    coord_ticket_ = 0;
    if (o.error != Status::Ok) {
      if (!plan_error_) plan_error_.emplace(o.error, "the slaves' coordination failed on a planning worker: " + o.error_message);
      coord_key_.clear();  // try again next step
      continue;
    }
    // The drones it was computed for, with the same master: otherwise a newer one is due.
    if (o.ids != ids || coord_master_ != m) {
      coord_key_.clear();
      continue;
    }
    apply_coordination(o, master);
    applied = true;
  }
  received_coord_.clear();
  return applied;
}

}  // namespace dronecine::director
