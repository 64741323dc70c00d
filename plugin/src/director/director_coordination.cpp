// The coordinator inside the director (paper section 7): slaves around the master's targets.
#include <chrono>

#include "director/director.hpp"

namespace dronecine::director {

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

std::vector<int> Director::assign_framings(const coordinate::CoordinationProblem& problem,
                                           const std::vector<coordinate::CoordDrone>& cds) {
  std::vector<int> assignment = problem.current_assignment();
  bool unassigned = false;
  for (size_t i = 0; i < cds.size(); ++i) unassigned |= !cds[i].master && assignment[i] < 0;
  if (unassigned) {
    const auto r = coordinate::min_conflict(problem, assignment, coord_settings_.search);
    coord_stats_.last_reassigned = r.reassigned;
    ++coord_stats_.assignments;
    return r.assignment;
  }
  const auto r = coordinate::local_repair(problem, assignment, coord_settings_.search);
  coord_stats_.last_reassigned = r.result.reassigned;
  if (r.result.reassigned > 0) ++coord_stats_.repairs;
  return r.result.assignment;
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
                                const std::vector<Id>& ids, const std::vector<coordinate::CoordDrone>& cds,
                                const Drone& master) {
  for (size_t i = 0; i < cds.size(); ++i) {
    if (cds[i].master) continue;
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

void Director::coordinate_slaves(const World& w) {
  coord_stats_.active = false;
  const Id m = master();
  if (!library_ || m.index == 0) return;
  const Drone& master = drones_.get(m);
  if (!master.frames_targets || master.mode == Mode::Idle) return;
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<Id> ids;
  const std::vector<coordinate::CoordDrone> cds = coordination_drones(ids);
  if (cds.size() < 2) return;
  coord_stats_.active = true;
  // Nothing the assignment depends on moved: keep it and spare the rebuild of every framing instance.
  if (coordination_unchanged(ids, cds, master)) {
    coord_stats_.last_ms = 0;
    return;
  }
  std::array<coordinate::TargetPose, 2> targets;
  const int count = master.view.target_count;
  for (int i = 0; i < count; ++i) {
    const Target& t = targets_.get(master.view.targets[i]);
    targets[i] = {t.position, t.yaw};
  }
  if (count == 1) targets[1] = targets[0];
  const coordinate::CoordinationProblem problem(*library_, cds, targets, count, w.scene, {}, coord_settings_);
  const std::vector<int> assignment = assign_framings(problem, cds);
  record_conflicts(problem, assignment, ids);
  apply_assignment(problem, assignment, ids, cds, master);
  coord_stats_.last_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace dronecine::director
