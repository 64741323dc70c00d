// The exact zero-roll orientation solver (docs/toric.md, "Exact zero-roll orientation").
//
// With roll = pitch = 0 the camera rotation is R = Rz(yaw) Rx(tilt). A target lands exactly on
// its desired screen position when R maps the unit desired ray u (camera frame) onto the unit
// target direction w (world frame). Rz keeps the z component, so the tilt alone must satisfy
//   (Rx(tilt) u).z = u_y sin(tilt) + u_z cos(tilt) = w_z,
// which has at most two solutions; each fixes the yaw from the horizontal components. Any pose
// placing every target exactly is therefore among the (at most two) poses placing the first
// target exactly, so checking them all decides existence: this part is closed form.
//
// When no exact pose exists, the least mean screen error is sought by Nelder-Mead from several
// starts: every pose that places one target exactly (or best, at a tilt limit), the look-at
// orientation, and the best points of a coarse yaw x tilt grid. The property test compares it
// against a brute-force grid search.
#include <algorithm>
#include <array>
#include <cmath>

#include "geometry/nelder_mead.hpp"
#include "orientation/feasible_orientation.hpp"

namespace dronecine::orientation {

using geometry::kPi;

namespace {

// Tilts within this of the interval count as inside it: the closed form's rounding.
constexpr double kTiltSlack = 1e-12;  // radians
// Coarse grid of starts for the least-error search: 24 yaws (15 degrees apart) times 7 tilts.
// With the single-target poses, the best kLocalStarts distinct ones (kDistinctStart radians
// apart) are refined: the brute-force property test found no basin these miss (a 12 x 4 grid
// with 3 starts missed one in the clang build).
constexpr int kGridYaw = 24, kGridTilt = 7, kLocalStarts = 5;
constexpr double kDistinctStart = 0.1;
// Initial simplex of a local search (radians).
constexpr double kSimplexStep = 0.15;
// Coarse stage of every start, then the fine stage (simplex and first compass step of a few
// coarse cells) for the best kFineStarts.
constexpr double kCoarseTolerance = 1e-3;
constexpr int kCoarseIterations = 80, kFineStarts = 2;
// The least-error pose is refined to this (radians) at most: a billionth of a radian moves a
// target ~1e-9 on screen, below anything the error could show; 1e-12 took 3x the evaluations.
constexpr double kFineTolerance = 1e-9;
constexpr double kFineStep = 4 * kCoarseTolerance;
// A warm search that ends within kDistinctStart of its start (in yaw and tilt: the multistart
// counts starts that near as one basin) stayed in the warm pose's basin, and is taken for a
// rise in error up to this (normalised units, the feasibility threshold) above the warm
// pose's previous one: next to an exact or nearly exact pose the least error is V-shaped in
// the eye's position, so a drone moving a few centimetres off it raises the error by more
// than kWarmErrorSlack without any change of basin (half the refusals in bench_coordination's
// DirectorStep were that). A search that left the basin keeps the tighter kWarmErrorSlack.
constexpr double kWarmSameBasinSlack = 0.02;

struct Candidate {
  double yaw, tilt;
};

double wrap(double a) { return std::remainder(a, 2 * kPi); }

// The yaw that turns the horizontal part of Rx(tilt) u onto that of w.
double yaw_for(const Vec3& u, const Vec3& w, double tilt) {
  const double uy = u.y() * std::cos(tilt) - u.z() * std::sin(tilt);
  return wrap(std::atan2(w.y(), w.x()) - std::atan2(uy, u.x()));
}

// Poses putting target i (desired ray u, direction w, both unit) on its desired position, or
// as close as a tilt limit allows.
void single_target_poses(const Vec3& u, const Vec3& w, const geometry::TiltInterval& tilt, std::vector<Candidate>& out) {
  const double r = std::hypot(u.y(), u.z()), beta = std::atan2(u.z(), u.y());
  if (r > 0) {
    // r sin(tilt + beta) = w_z; beyond |w_z| > r the nearest is the extreme of the sine.
    const double s = std::asin(std::clamp(w.z() / r, -1.0, 1.0));
    for (double t : {s - beta, kPi - s - beta}) {
      t = wrap(t);
      if (t >= tilt.min - kTiltSlack && t <= tilt.max + kTiltSlack) {
        t = tilt.clamp(t);
        out.push_back({yaw_for(u, w, t), t});
      }
    }
  }
  for (double t : {tilt.min, tilt.max}) out.push_back({yaw_for(u, w, t), t});
}

struct Evaluator {
  const geometry::CameraModel& cam;
  const Vec3& eye;
  std::span<const Vec3> targets;
  std::span<const Vec2> desired;
  const geometry::TiltInterval& tilt;
  int evaluations = 0;
  // Per target: direction from the eye, and the desired position in tangent units.
  std::vector<Vec3> dir;
  double th = 0, tv = 0;

  Evaluator(const geometry::CameraModel& c, const Vec3& e, std::span<const Vec3> t, std::span<const Vec2> d,
            const geometry::TiltInterval& ti)
      : cam(c), eye(e), targets(t), desired(d), tilt(ti), th(geometry::tan_half_fov_h(c)), tv(geometry::tan_half_fov_v(c)) {
    for (const Vec3& p : t) dir.push_back(p - e);
  }

  Orientation pose(double yaw, double t) const {
    Orientation o;
    o.yaw = wrap(yaw);
    o.tilt = tilt.clamp(t);
    return o;
  }
  // mean_screen_error(residuals(...)) without allocation or Eigen rotations: this runs
  // hundreds of times per solve. R = Rz(yaw) Rx(tilt) written out, so v = R^T d.
  double error(double yaw, double t) {
    t = tilt.clamp(t);
    return error_cs(std::cos(yaw), std::sin(yaw), std::cos(t), std::sin(t));
  }
  // The same from the cosines and sines (the start grid shares them across its rows).
  double error_cs(double cy, double sy, double ct, double st) {
    ++evaluations;
    double sum = 0;
    for (size_t i = 0; i < dir.size(); ++i) {
      const Vec3& d = dir[i];
      const double h1 = cy * d.x() + sy * d.y(), h2 = -sy * d.x() + cy * d.y();
      const Vec3 v(h1, ct * h2 + st * d.z(), -st * h2 + ct * d.z());
      if (v.y() > 0) {
        const double depth = std::max(v.y(), geometry::kMinDepth);
        const double ex = v.x() / (depth * th) - desired[i].x(), ey = v.z() / (depth * tv) - desired[i].y();
        sum += std::sqrt(ex * ex + ey * ey);  // not hypot: 3x slower, and no overflow is possible here
      } else {
        const Vec3 ray = geometry::view_ray_camera_frame(cam, desired[i]);
        sum += kBehindPenalty + std::atan2(ray.cross(v).norm(), ray.dot(v));
      }
    }
    return sum / static_cast<double>(dir.size());
  }
};

struct LocalResult {
  double yaw, tilt, error;
  bool converged;
};

// Nelder-Mead on (yaw, tilt); the tilt is clamped inside the evaluation, so a minimum on a
// tilt limit is reached from the flat outside.
LocalResult nelder_mead(Evaluator& ev, Candidate start, double epsilon, int max_iterations, double step = kSimplexStep) {
  const auto m = geometry::nelder_mead([&](const Vec2& x) { return ev.error(x.x(), x.y()); }, Vec2(start.yaw, start.tilt),
                                       step, epsilon, max_iterations);
  return {m.x.x(), ev.tilt.clamp(m.x.y()), m.value, m.converged};
}

// Compass search from a Nelder-Mead result: Nelder-Mead's simplex collapses on a tilt limit
// (where the clamped error is flat in tilt) and stalls in the V-shaped valley of a target
// placed exactly; axis moves with a halving step get out of both. Converged when no move of
// the final step (below epsilon) improves.
LocalResult polish(Evaluator& ev, LocalResult l, double epsilon, int max_iterations, double step) {
  int moves = 0;
  for (double h = step; h >= epsilon / 2; h *= 0.5) {
    for (bool moved = true; moved && moves < max_iterations;) {
      moved = false;
      for (const auto& [dy, dt] : {std::pair{h, 0.0}, {-h, 0.0}, {0.0, h}, {0.0, -h}}) {
        const double t = ev.tilt.clamp(l.tilt + dt);
        if (dt != 0 && t == l.tilt) continue;
        const double e = ev.error(l.yaw + dy, t);
        if (e < l.error) {
          l = {wrap(l.yaw + dy), t, e, false};
          moved = true;
          ++moves;
        }
      }
    }
  }
  l.converged = moves < max_iterations;
  return l;
}

bool all_exact(const std::vector<TargetResidual>& r) {
  return std::all_of(r.begin(), r.end(), [](const TargetResidual& t) { return t.screen_error <= kExactTolerance; });
}

}  // namespace

OrientationResult solve_exact(const Vec3& eye, std::span<const Vec3> targets, std::span<const Vec2> desired,
                              const geometry::CameraModel& cam, const geometry::TiltInterval& tilt,
                              const OrientationSettings& settings, const WarmStart* warm) {
  Evaluator ev(cam, eye, targets, desired, tilt);
  OrientationResult best;
  best.orientation = look_at_orientation(eye, targets, tilt);
  best.residuals = residuals(cam, eye, best.orientation, targets, desired);
  best.mean_screen_error = best.initial_mean_screen_error = mean_screen_error(best.residuals);
  bool best_converged = false;
  const auto consider = [&](double yaw, double t, bool converged) {
    const Orientation o = ev.pose(yaw, t);
    std::vector<TargetResidual> r = residuals(cam, eye, o, targets, desired);
    const double e = mean_screen_error(r);
    if (e < best.mean_screen_error || (e == best.mean_screen_error && converged && !best_converged)) {
      best.orientation = o;
      best.residuals = std::move(r);
      best.mean_screen_error = e;
      best_converged = converged;
    }
  };

  std::vector<Candidate> starts;
  for (size_t i = 0; i < targets.size(); ++i) {
    const Vec3 u = geometry::view_ray_camera_frame(cam, desired[i]).normalized();
    const Vec3 w = (targets[i] - eye).normalized();
    single_target_poses(u, w, tilt, starts);
  }
  // The closed form: an exact pose, if any, is among the first target's poses.
  for (const Candidate& c : starts) {
    std::vector<TargetResidual> r = residuals(cam, eye, ev.pose(c.yaw, c.tilt), targets, desired);
    if (all_exact(r)) consider(c.yaw, c.tilt, true);
  }
  best.iterations = 1;
  if (all_exact(best.residuals)) {
    best.exact = best.converged = true;
    return best;
  }

  const double fine = std::max(settings.epsilon, kFineTolerance);
  if (warm) {
    // Per-frame solving: one fine local search from last frame's pose, taken if it lands
    // where that pose was (in error); the full search below otherwise.
    const LocalResult l = polish(ev, nelder_mead(ev, {warm->pose.yaw, tilt.clamp(warm->pose.tilt)}, fine, settings.max_iterations, kFineStep),
                                 fine, settings.max_iterations, kFineStep);
    const bool same_basin = std::abs(wrap(l.yaw - warm->pose.yaw)) < kDistinctStart &&
                            std::abs(l.tilt - tilt.clamp(warm->pose.tilt)) < kDistinctStart;
    const double slack = same_basin ? kWarmSameBasinSlack : kWarmErrorSlack;
    if (l.converged && l.error <= warm->mean_screen_error + slack) {
      consider(l.yaw, l.tilt, true);
      best.iterations = ev.evaluations;
      best.converged = best_converged;
      best.exact = all_exact(best.residuals);
      best.warm = true;
      return best;
    }
  }

  // No exact pose: least mean error, refined from the best few distinct starts among the
  // single-target poses, the look-at orientation and a coarse grid.
  starts.push_back({best.orientation.yaw, best.orientation.tilt});
  std::vector<std::pair<double, Candidate>> scored;
  for (const Candidate& c : starts) scored.push_back({ev.error(c.yaw, c.tilt), c});
  // The grid: its 24 yaws and 7 tilts take 31 sines and cosines, not two pairs per cell (the
  // same values ev.error computes: the grid's tilts are inside the interval).
  std::array<std::array<double, 2>, kGridTilt> tilt_cs;
  for (int j = 0; j < kGridTilt; ++j) {
    const double t = tilt.clamp(tilt.min + (tilt.max - tilt.min) * j / (kGridTilt - 1));
    tilt_cs[j] = {std::cos(t), std::sin(t)};
  }
  for (int i = 0; i < kGridYaw; ++i) {
    const double yaw = -kPi + 2 * kPi * i / kGridYaw, cy = std::cos(yaw), sy = std::sin(yaw);
    for (int j = 0; j < kGridTilt; ++j) {
      const Candidate c{yaw, tilt.min + (tilt.max - tilt.min) * j / (kGridTilt - 1)};
      scored.push_back({ev.error_cs(cy, sy, tilt_cs[j][0], tilt_cs[j][1]), c});
    }
  }
  std::sort(scored.begin(), scored.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<Candidate> chosen;
  for (const auto& sc : scored) {
    const Candidate& c = sc.second;  // not a structured binding: clang 14 cannot capture one
    const bool distinct = std::none_of(chosen.begin(), chosen.end(), [&](const Candidate& o) {
      return std::abs(wrap(o.yaw - c.yaw)) < kDistinctStart && std::abs(o.tilt - c.tilt) < kDistinctStart;
    });
    if (distinct) chosen.push_back(c);
    if (static_cast<int>(chosen.size()) == kLocalStarts) break;
  }
  // Every start is run down to a coarse tolerance; only the best two are refined: the basins
  // are told apart at 1e-3 rad, and refining every start cost 3x the evaluations.
  std::vector<LocalResult> coarse;
  for (const Candidate& c : chosen) coarse.push_back(nelder_mead(ev, c, std::max(settings.epsilon, kCoarseTolerance), kCoarseIterations));
  std::sort(coarse.begin(), coarse.end(), [](const LocalResult& a, const LocalResult& b) { return a.error < b.error; });
  for (size_t k = 0; k < coarse.size(); ++k) {
    if (static_cast<int>(k) >= kFineStarts) {
      consider(coarse[k].yaw, coarse[k].tilt, false);
      continue;
    }
    const LocalResult l = polish(ev, nelder_mead(ev, {coarse[k].yaw, coarse[k].tilt}, fine, settings.max_iterations, kFineStep),
                                 fine, settings.max_iterations, kFineStep);
    consider(l.yaw, l.tilt, l.converged);
  }
  best.iterations = ev.evaluations;
  best.converged = best_converged;
  best.exact = all_exact(best.residuals);
  return best;
}

}  // namespace dronecine::orientation
