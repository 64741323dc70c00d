#include "coordinate/coordinator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <utility>

#include "common/error.hpp"
#include "orientation/feasible_orientation.hpp"
#include "scene/scene.hpp"

namespace dronecine::coordinate {

namespace {

// Screen positions a framing's orientation aims for: two targets symmetric about the
// centre on the horizontal midline, one target slightly above the centre (head room).
std::vector<geometry::Vec2> framing_screen(const framing::Framing& f, const geometry::CameraModel& cam) {
  if (f.target_count == 1) return {geometry::Vec2(0, 0.15)};
  // Each target half the framing's alpha off the optical axis.
  const double x = std::tan(0.5 * f.alpha.centre()) / geometry::tan_half_fov_h(cam);
  const double sx = std::min(x, 0.9);
  return {geometry::Vec2(-sx, 0), geometry::Vec2(sx, 0)};
}

// The nearest free point just outside the frustum's side planes from p inside it: across the
// nearest side first (the near and far planes would lead behind the master or 40 m away).
std::optional<Vec3> out_of_shot(const geometry::Frustum& f, const Vec3& p, double radius, const scene::Scene* scene) {
  std::array<std::pair<double, int>, 4> sides;
  for (int i = 0; i < 4; ++i) sides[i] = {f.planes[i].n.dot(p) + f.planes[i].d, i};
  std::sort(sides.begin(), sides.end());
  for (const double margin : {0.3, 0.8})
    for (const auto& [inside, i] : sides) {
      const Vec3 q = p - (inside + radius + margin) * f.planes[i].n;
      if (!f.contains(q) && (!scene || !scene->sphere_collides(q, radius))) return q;
    }
  return std::nullopt;
}

}  // namespace

geometry::CameraModel widened(const geometry::CameraModel& cam, double margin) {
  geometry::CameraModel w = cam;
  const double fh = std::min(cam.fov_h + 2 * margin, geometry::kPi * 0.95);
  const double fv = std::min(geometry::fov_v(cam) + 2 * margin, geometry::kPi * 0.95);
  w.fov_h = fh;
  w.aspect = std::tan(fh / 2) / std::tan(fv / 2);
  return w;
}

CoordinationProblem::CoordinationProblem(const framing::FramingLibrary& library, std::vector<CoordDrone> drones,
                                         const std::array<TargetPose, 2>& targets, int target_count,
                                         const scene::Scene* scene, const PathCost& cost,
                                         const CoordinationSettings& settings)
    : drones_(std::move(drones)), s_(settings), library_(&library), targets_(targets), target_count_(target_count) {
  if (target_count != 1 && target_count != 2) fail(Status::InvalidArgument, "target_count must be 1 or 2, got ", target_count);
  set_master();
  candidates_.resize(drones_.size());
  for (int d = 0; d < drone_count(); ++d) add_candidates(d, library, targets, target_count, scene, cost);
}

void CoordinationProblem::set_master() {
  for (size_t d = 0; d < drones_.size(); ++d)
    if (drones_[d].master) {
      if (master_ >= 0) fail(Status::InvalidArgument, "more than one master drone (", master_, " and ", d, ")");
      master_ = static_cast<int>(d);
      master_frustum_ = geometry::make_frustum(widened(drones_[d].model.camera, s_.master_view_margin), drones_[d].master_pose);
    }
}

namespace {

Vec3 middle(const std::array<TargetPose, 2>& targets, int target_count) {
  return target_count == 2 ? Vec3(0.5 * (targets[0].position + targets[1].position)) : targets[0].position;
}

bool same_model(const CoordDrone& a, const CoordDrone& b) {
  const auto& ca = a.model.camera;
  const auto& cb = b.model.camera;
  return a.master == b.master && a.radius == b.radius && a.model.safety_distance == b.model.safety_distance &&
         ca.fov_h == cb.fov_h && ca.aspect == cb.aspect && ca.near_clip == cb.near_clip && ca.far_clip == cb.far_clip &&
         a.model.tilt.min == b.model.tilt.min && a.model.tilt.max == b.model.tilt.max;
}

}  // namespace

void CoordinationProblem::place(Candidate& c, const FramingInstance& inst, const framing::Framing& fr,
                                const std::array<TargetPose, 2>& targets, const CoordDrone& drone, const Candidate* warm) const {
  c.destination = inst.at(c.u);
  std::vector<Vec3> pts;
  if (fr.target_count == 1) pts.push_back(targets[fr.subject].position);
  else pts = {targets[0].position, targets[1].position};
  const auto want = framing_screen(fr, drone.model.camera);
  orientation::WarmStart ws;
  if (warm) {
    ws.pose.yaw = warm->pose.yaw;
    ws.pose.tilt = warm->pose.tilt;
    ws.mean_screen_error = warm->pose_error;
  }
  const auto o = orientation::solve_orientation(c.destination, pts, want, drone.model.camera, drone.model.tilt, {},
                                                warm ? &ws : nullptr);
  c.pose_error = o.mean_screen_error;
  c.pose.position = c.destination;
  c.pose.yaw = o.orientation.yaw;
  c.pose.tilt = o.orientation.tilt;
  c.frustum = geometry::make_frustum(drone.model.camera, c.pose);
  Vec3 aim = Vec3::Zero();
  for (const auto& p : pts) aim += p;
  c.view_dir = (aim / static_cast<double>(pts.size()) - c.destination).normalized();
}

void CoordinationProblem::finish(Candidate& c, int d, const scene::Scene* scene, const PathCost& cost) const {
  const CoordDrone& drone = drones_[d];
  if (c.valid && scene) c.collides = scene->sphere_collides(c.destination, drone.radius);
  if (c.valid) c.cost = cost ? cost(d, drone.position, c.destination) : (c.destination - drone.position).norm();
  if (!std::isfinite(c.cost)) c.collides = true;  // unreachable: as bad as inside a wall
  if (std::find(drone.excluded.begin(), drone.excluded.end(), c.framing) != drone.excluded.end()) c.collides = true;
}

void CoordinationProblem::add_master(int d, const Vec3& mid) {
  const CoordDrone& drone = drones_[d];
  Candidate c;
  c.destination = drone.master_pose.position;
  c.pose = drone.master_pose;
  c.frustum = master_frustum_;
  c.view_dir = (mid - c.destination).normalized();
  candidates_[d].push_back(c);
}

void CoordinationProblem::add_candidates(int d, const framing::FramingLibrary& library,
                                         const std::array<TargetPose, 2>& targets, int target_count,
                                         const scene::Scene* scene, const PathCost& cost) {
  const CoordDrone& drone = drones_[d];
  const Vec3 mid = middle(targets, target_count);
  if (drone.master) return add_master(d, mid);
  for (size_t f = 0; f < library.framings.size(); ++f) {
    const framing::Framing& fr = library.framings[f];
    if (fr.target_count > target_count) continue;
    Candidate c;
    c.framing = static_cast<int>(f);
    try {
      const FramingInstance inst(fr, targets, drone.model.safety_distance);
      if (master_ >= 0) {
        // classify and largest_free_part on the region's samples (the same answers), kept for
        // the next frame's problem (moved).
        auto samples = std::make_shared<RegionSamples>(sample_region(inst));
        c.in_master_view = visibility_of(*samples, master_frustum_);
        // Partly seen by the master: aim for the centre of the largest part it cannot see.
        if (c.in_master_view != Visibility::NotVisible)
          if (auto free = largest_free_part(*samples, master_frustum_)) c.u = *free;
        c.samples = std::move(samples);
      }
      place(c, inst, fr, targets, drone);
    } catch (const Error&) {
      c.valid = false;  // e.g. targets too close for this framing: never chosen
    }
    finish(c, d, scene, cost);
    candidates_[d].push_back(c);
  }
  add_standby(d, mid, scene, cost);
}

void CoordinationProblem::add_standby(int d, const Vec3& mid, const scene::Scene* scene, const PathCost& cost) {
  const CoordDrone& drone = drones_[d];
  // Standing by: hover where it is, looking at the targets. A slave already inside the
  // master's shot (a master switch can put it there) stands by just outside it instead: with
  // every framing in the shot too, hovering in place would leave a hard conflict no repair
  // can remove, and it would stay in the picture.
  Candidate standby;
  standby.destination = drone.position;
  if (master_ >= 0 && master_frustum_.contains(drone.position))
    if (const auto out = out_of_shot(master_frustum_, drone.position, drone.radius, scene)) standby.destination = *out;
  standby.pose.position = standby.destination;
  const Vec3 look = mid - standby.destination;
  standby.pose.yaw = std::atan2(-look.x(), look.y());
  standby.frustum = geometry::make_frustum(drone.model.camera, standby.pose);
  standby.view_dir = look.norm() > 0 ? Vec3(look.normalized()) : Vec3(Vec3::UnitY());
  if (master_ >= 0)
    standby.in_master_view = master_frustum_.contains(standby.destination) ? Visibility::Full : Visibility::NotVisible;
  if (standby.destination != drone.position)
    standby.cost = cost ? cost(d, drone.position, standby.destination) : (standby.destination - drone.position).norm();
  if (!std::isfinite(standby.cost)) standby.in_master_view = Visibility::Full;  // unreachable: stays in the shot
  candidates_[d].push_back(standby);
}

std::optional<CoordinationProblem> CoordinationProblem::moved(const CoordinationProblem& prev,
                                                              const framing::FramingLibrary& library,
                                                              std::vector<CoordDrone> drones,
                                                              const std::array<TargetPose, 2>& targets, int target_count,
                                                              const scene::Scene* scene, const PathCost& cost,
                                                              const CoordinationSettings& settings) {
  if (prev.library_ != &library || prev.target_count_ != target_count || prev.drones_.size() != drones.size())
    return std::nullopt;
  for (size_t d = 0; d < drones.size(); ++d)
    if (!same_model(prev.drones_[d], drones[d])) return std::nullopt;
  const Vec3 by = targets[0].position - prev.targets_[0].position;
  for (int i = 0; i < target_count; ++i) {
    if (targets[i].yaw != prev.targets_[i].yaw) return std::nullopt;
    if (!((targets[i].position - prev.targets_[i].position - by).norm() <= kRigidTolerance)) return std::nullopt;
  }
  const auto& ps = prev.s_;
  if (ps.min_drone_distance != settings.min_drone_distance || ps.min_view_angle != settings.min_view_angle ||
      ps.master_view_margin != settings.master_view_margin || ps.standby_penalty != settings.standby_penalty ||
      ps.hard_weight != settings.hard_weight || ps.soft_weight != settings.soft_weight || ps.cost_scale != settings.cost_scale)
    return std::nullopt;

  CoordinationProblem p;
  p.drones_ = std::move(drones);
  p.s_ = settings;
  p.library_ = &library;
  p.targets_ = targets;
  p.target_count_ = target_count;
  p.set_master();
  p.candidates_.resize(p.drones_.size());
  const Vec3 mid = middle(targets, target_count);
  for (int d = 0; d < p.drone_count(); ++d) {
    const CoordDrone& drone = p.drones_[d];
    if (drone.master) {
      p.add_master(d, mid);
      continue;
    }
    for (const Candidate& old : prev.candidates_[d]) {
      if (old.framing < 0) continue;  // the stand-by: made anew below
      Candidate c;
      c.framing = old.framing;
      c.valid = old.valid;  // validity depends on the targets' relative geometry only
      if (c.valid) {
        const framing::Framing& fr = library.framings[static_cast<size_t>(c.framing)];
        if (p.master_ >= 0 && old.samples) {
          auto samples = std::make_shared<RegionSamples>(translated(*old.samples, by));
          c.in_master_view = visibility_of(*samples, p.master_frustum_);
          if (c.in_master_view != Visibility::NotVisible)
            if (auto free = largest_free_part(*samples, p.master_frustum_)) c.u = *free;
          c.samples = std::move(samples);
        }
        if (c.u == old.u && (p.master_ >= 0) == (prev.master_ >= 0)) {
          c.destination = old.destination + by;
          c.pose = old.pose;
          c.pose.position = c.destination;
          c.pose_error = old.pose_error;
          c.frustum = geometry::make_frustum(drone.model.camera, c.pose);
          c.view_dir = old.view_dir;
        } else {
          try {
            p.place(c, FramingInstance(fr, targets, drone.model.safety_distance), fr, targets, drone, &old);
          } catch (const Error&) {
            c.valid = false;
          }
        }
      }
      p.finish(c, d, scene, cost);
      p.candidates_[d].push_back(c);
    }
    p.add_standby(d, mid, scene, cost);
  }
  return p;
}

int CoordinationProblem::candidate_of_framing(int d, int framing) const {
  for (int c = 0; c < candidate_count(d); ++c)
    if (candidates_[d][c].framing == framing) return c;
  return -1;
}

std::vector<int> CoordinationProblem::current_assignment() const {
  std::vector<int> a(drones_.size(), -1);
  for (int d = 0; d < drone_count(); ++d) {
    const CoordDrone& cd = drones_[d];
    a[d] = cd.master ? 0 : (cd.framing < 0 && !cd.standing_by) ? -1 : candidate_of_framing(d, cd.framing);
  }
  return a;
}

std::vector<Conflict> CoordinationProblem::pair_conflicts(int a, int ca, int b, int cb) const {
  std::vector<Conflict> out;
  const Candidate& A = candidates_[a][ca];
  const Candidate& B = candidates_[b][cb];
  if (!A.valid || !B.valid) return out;
  if ((A.destination - B.destination).norm() < s_.min_drone_distance) out.push_back({ConflictKind::Collision, true, a, b});
  const bool a_master = drones_[a].master, b_master = drones_[b].master;
  if (a_master || b_master) {
    // No drone in the master's shot (hard); the slave may see the master (soft).
    const Candidate& slave = a_master ? B : A;
    const int si = a_master ? b : a, mi = a_master ? a : b;
    if (master_frustum_.contains(slave.destination) || slave.in_master_view == Visibility::Full)
      out.push_back({ConflictKind::Visibility, true, mi, si});
    if (slave.frustum.contains(drones_[mi].master_pose.position)) out.push_back({ConflictKind::Visibility, false, si, mi});
  } else {
    if (A.frustum.contains(B.destination)) out.push_back({ConflictKind::Visibility, false, a, b});
    if (B.frustum.contains(A.destination)) out.push_back({ConflictKind::Visibility, false, b, a});
  }
  const bool standing_by = (!a_master && A.framing < 0) || (!b_master && B.framing < 0);
  if (!standing_by && std::acos(std::clamp(A.view_dir.dot(B.view_dir), -1.0, 1.0)) < s_.min_view_angle)
    out.push_back({ConflictKind::Angle, false, a, b});
  return out;
}

double CoordinationProblem::pair_conflict(int a, int ca, int b, int cb) const {
  double w = 0;
  for (const auto& c : pair_conflicts(a, ca, b, cb)) w += c.hard ? s_.hard_weight : s_.soft_weight;
  return w;
}

double CoordinationProblem::unary_conflict(int a, int ca) const {
  const Candidate& c = candidates_[a][ca];
  if (!c.valid || c.collides) return s_.hard_weight;
  return !drones_[a].master && c.framing < 0 ? s_.standby_penalty : 0.0;
}

double CoordinationProblem::cost(int a, int ca) const { return candidates_[a][ca].cost / s_.cost_scale; }

std::vector<Conflict> CoordinationProblem::conflicts(const std::vector<int>& assignment) const {
  std::vector<Conflict> out;
  for (int a = 0; a < drone_count(); ++a) {
    if (assignment[a] < 0) continue;
    if (unary_conflict(a, assignment[a]) >= s_.hard_weight) out.push_back({ConflictKind::Collision, true, a, -1});
    for (int b = a + 1; b < drone_count(); ++b) {
      if (assignment[b] < 0) continue;
      auto p = pair_conflicts(a, assignment[a], b, assignment[b]);
      out.insert(out.end(), p.begin(), p.end());
    }
  }
  return out;
}

}  // namespace dronecine::coordinate
