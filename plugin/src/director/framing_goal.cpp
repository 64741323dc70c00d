// Roll-aware viewpoints (docs/toric.md): at a DTS point the targets are seen under exactly the
// angle alpha between their desired view rays, so one rotation R maps the desired rays (camera
// frame) onto the target directions (world frame). R = Rz(yaw) Rx(t) Ry(roll) has the camera's
// right axis R e_x with z component -cos(t) sin(roll), up axis z component cos(t) cos(roll) and
// forward axis z component sin(t): the zero-roll camera with tilt t realises the composition
// exactly iff the implied roll atan2(-(R e_x).z, (R e_z).z) is 0 and t lies in the gimbal
// interval. Both are smooth functions of (phi, theta); their zero set on the alpha
// surface is a curve (a gimbal) or isolated points (a fixed camera).
#include "director/framing_goal.hpp"

#include <algorithm>
#include <cmath>

#include "geometry/nelder_mead.hpp"
#include "orientation/feasible_orientation.hpp"

namespace dronecine::director {

namespace {

// The search favours the nearest realisable view with this weight on the squared DTS
// distance (per squared radian of violation): small enough that the chosen point's
// violation stays below 1e-6 rad (a millionth of the screen), large enough to pick the
// nearest point of the zero set rather than any.
constexpr double kDistanceWeight = 1e-6;
// A scan of the disc: rings at fractions of the tolerance, this many points per ring.
constexpr int kRings = 4, kRingPoints = 16;
// Local search: first simplex (DTS units) cold and warm, and its stopping size.
constexpr double kColdStep = 0.05, kWarmStep = 0.01, kStopSize = 1e-7;
constexpr int kMaxIterations = 200;

Mat3 frame(const Vec3& a, const Vec3& b) {
  const Vec3 e1 = a.normalized();
  const Vec3 e2 = a.cross(b).normalized();
  Mat3 m;
  m.col(0) = e1;
  m.col(1) = e2;
  m.col(2) = e1.cross(e2);
  return m;
}

}  // namespace

double zero_roll_violation(const toric::TwoTargets& t, double alpha, double phi, double theta, const Vec2 screen[2],
                           const geometry::CameraModel& cam, const geometry::TiltInterval& tilt) {
  const Vec3 eye = toric::dts_to_world(t, {alpha, std::clamp(phi, -1.0, 1.0), std::clamp(theta, -1.0, 1.0)});
  const Vec3 ua = geometry::view_ray_camera_frame(cam, screen[0]), ub = geometry::view_ray_camera_frame(cam, screen[1]);
  const Vec3 wa = t.a - eye, wb = t.b - eye;
  // Near the targets the DTS leaves the toric surface for the safety spheres, where the
  // targets are no longer seen under alpha: there no rotation maps both desired rays onto
  // them, and the angle's mismatch is part of the violation (also on the line through the
  // targets, where their directions are parallel: any roll, but only one ray placed).
  const auto angle = [](const Vec3& p, const Vec3& q) { return std::atan2(p.cross(q).norm(), p.dot(q)); };
  const double mismatch = std::abs(angle(wa, wb) - angle(ua, ub));
  if (ua.cross(ub).squaredNorm() < 1e-24 || wa.cross(wb).squaredNorm() < 1e-24) return mismatch;
  const Mat3 R = frame(wa, wb) * frame(ua, ub).transpose();
  const double implied_tilt = std::asin(std::clamp(R(2, 1), -1.0, 1.0));
  // The implied roll from (R e_x).z = -cos(t) sin(roll) and (R e_z).z = cos(t) cos(roll):
  // (R e_x).z = 0 alone also holds upside down (roll = pi).
  const double implied_roll = std::atan2(-R(2, 0), R(2, 2));
  return std::abs(implied_roll) + std::abs(implied_tilt - tilt.clamp(implied_tilt)) + mismatch;
}

namespace {

// Within the tolerance disc about the asked view and the DTS square; theta keeps its sign
// (the side of the line of interest decides which target is on the left).
Vec2 inside_tolerance(Vec2 p, const Vec2& asked, double tolerance) {
  const Vec2 d = p - asked;
  if (d.norm() > tolerance) p = asked + d * (tolerance / d.norm());
  p.x() = std::clamp(p.x(), -1.0, 1.0);
  p.y() = asked.y() >= 0 ? std::clamp(p.y(), 0.0, 1.0) : std::clamp(p.y(), -1.0, 0.0);
  return p;
}

}  // namespace

ZeroRollView least_residual_view(const toric::TwoTargets& t, double alpha, double phi, double theta, double tolerance,
                                 const Vec2 screen[2], const geometry::CameraModel& cam, const geometry::TiltInterval& tilt,
                                 const Vec2& start, double step, int max_iterations) {
  const Vec2 asked(phi, theta);
  const Vec3 pts[2] = {t.a, t.b};
  const auto residual = [&](const Vec2& q) {
    const Vec3 eye = toric::dts_to_world(t, {alpha, q.x(), q.y()});
    if ((eye - t.a).norm() < 1e-6 || (eye - t.b).norm() < 1e-6) return 1e9;
    return orientation::solve_orientation(eye, pts, {screen, 2}, cam, tilt).mean_screen_error;
  };
  // The same small pull towards the asked view as the implied-roll search: among equally
  // good views, the nearest.
  const auto cost = [&](const Vec2& p) {
    const Vec2 q = inside_tolerance(p, asked, tolerance);
    return residual(q) + kDistanceWeight * (q - asked).squaredNorm();
  };
  const auto m = geometry::nelder_mead(cost, inside_tolerance(start, asked, tolerance), step, 1e-4, max_iterations);
  const Vec2 q = inside_tolerance(m.x, asked, tolerance);
  ZeroRollView out{q.x(), q.y(), zero_roll_violation(t, alpha, q.x(), q.y(), screen, cam, tilt), true, residual(q)};
  return out;
}

ZeroRollView roll_aware_view(const toric::TwoTargets& t, double alpha, double phi, double theta, double tolerance,
                             const Vec2 screen[2], const geometry::CameraModel& cam, const geometry::TiltInterval& tilt,
                             const ZeroRollView* warm) {
  const Vec2 asked(phi, theta);
  const auto inside = [&](Vec2 p) { return inside_tolerance(p, asked, tolerance); };
  const auto violation = [&](const Vec2& p) {
    const Vec2 q = inside(p);
    return zero_roll_violation(t, alpha, q.x(), q.y(), screen, cam, tilt);
  };
  const auto cost = [&](const Vec2& p) {
    const Vec2 q = inside(p);
    const double v = violation(q);
    return v * v + kDistanceWeight * (q - asked).squaredNorm();
  };
  ZeroRollView out{phi, theta, violation(asked)};
  if (!(tolerance > 0) || out.violation == 0) return out;
  Vec2 start = asked;
  double step = kColdStep;
  if (warm) {
    start = inside(Vec2(warm->phi, warm->theta));
    step = kWarmStep;
  } else {
    double best = cost(asked);
    for (int r = 1; r <= kRings; ++r)
      for (int k = 0; k < kRingPoints; ++k) {
        const double a = 2 * geometry::kPi * k / kRingPoints;
        const Vec2 p = inside(asked + tolerance * r / kRings * Vec2(std::cos(a), std::sin(a)));
        const double c = cost(p);
        if (c < best) best = c, start = p;
      }
  }
  const auto m = geometry::nelder_mead(cost, start, step, kStopSize, kMaxIterations);
  const Vec2 q = inside(m.x);
  const double v = violation(q);
  // Never worse than the asked view.
  if (v < out.violation) out = {q.x(), q.y(), v};
  return out;
}

}  // namespace dronecine::director

// The director's side: which view a request flies to, and whether it can be realised.
#include <optional>
#include <utility>

#include "director/director.hpp"
#include "orientation/feasible_orientation.hpp"
#include "toric/toric_surface.hpp"

namespace dronecine::director {

namespace {

// The roll-aware viewpoint must leave this much less mean screen error than the asked one to
// be flown to (normalised units): giving up view angle for less is not worth it.
constexpr double kRollAwareGain = 0.005;
// The least-residual search (least_residual_view): frames between refinements (0.5 s at 30
// Hz), first simplex and iteration cap cold (a request) and when refining the last choice.
// Each evaluation is an orientation solve (20-70 us): 60 iterations cost a few milliseconds
// once per request, 15 a fraction of one every half second.
constexpr int kResidualSearchFrames = 15;
constexpr double kColdResidualStep = 0.08, kRefineStep = 0.02;
constexpr int kColdResidualIterations = 60, kRefineIterations = 15;

}  // namespace

void Director::update_framing_goal(Drone& d, bool cold) {
  if (d.mode != Mode::Framing || d.assigned_viewpoint) return;
  const ViewRequest& v = d.view;
  const auto& model = d.spec.model;
  // The goal is where the targets will be when the drone arrives (anticipation.cpp).
  const double horizon = d.horizon;
  std::optional<std::pair<toric::TwoTargets, double>> tt_alpha;  // two targets: the surface searched
  if (v.target_count == 2) {
    const auto& cam = model.camera;
    const toric::TwoTargets tt{targets_.get(v.targets[0]).position + horizon * target_velocity(v.targets[0]),
                               targets_.get(v.targets[1]).position + horizon * target_velocity(v.targets[1]),
                               model.safety_distance};
    const double alpha = std::min(toric::alpha_from_screen(v.screen[0], v.screen[1], cam.fov_h, cam.aspect),
                                  0.999 * toric::max_alpha(tt));
    const ZeroRollView* warm = cold || !d.view_goal ? nullptr : &*d.view_goal;
    if (cold || !d.view_goal || !d.view_goal->by_residual)
      d.view_goal = roll_aware_view(tt, alpha, v.phi, v.theta, v.view_tolerance, v.screen, cam, model.tilt, warm);
    tt_alpha = {tt, alpha};
  }
  // The residual the zero-roll camera leaves at the chosen viewpoint and at the asked one,
  // for the targets there. The chosen view is taken only when it leaves less: the search
  // minimises the implied roll, and where the zero set is out of reach the point with the
  // least roll need not be the one with the least screen error.
  const bool was_taken = d.roll_aware_taken && !cold;
  d.roll_aware_taken = false;
  const Vec3 asked = viewpoint(d, horizon);
  d.out.asked_viewpoint = asked;
  std::vector<Vec3> pts;
  for (int i = 0; i < v.target_count; ++i) pts.push_back(targets_.get(v.targets[i]).position + horizon * target_velocity(v.targets[i]));
  const auto degenerate = [&](const Vec3& eye) {
    for (const auto& p : pts)
      if ((p - eye).norm() < 1e-6) return true;
    return false;
  };
  // A new request (cold) always gets the full search: feasibility is a statement about it.
  if (cold) d.goal_memo.warm.reset(), d.asked_memo.warm.reset();
  if (degenerate(asked)) return;
  const auto at_asked = solve_per_frame(d.asked_memo, d, asked, pts);
  d.out.framing_best_residual = at_asked.mean_screen_error;
  if (d.view_goal) {
    d.roll_aware_taken = true;
    const Vec3 chosen = viewpoint(d, horizon);
    d.roll_aware_taken = false;
    if (!degenerate(chosen)) {
      const auto at_chosen = solve_per_frame(d.goal_memo, d, chosen, pts);
      // With hysteresis: the two views can be metres apart, and a goal flipping between
      // them every few frames is never reached.
      const double margin = was_taken ? -kRollAwareGain : kRollAwareGain;
      if (at_chosen.mean_screen_error < at_asked.mean_screen_error - margin) {
        d.roll_aware_taken = true;
        d.out.framing_best_residual = at_chosen.mean_screen_error;
      }
    }
  }
  // Not realisable from the roll-aware or the asked view: search the disc for the least
  // screen error itself, at request time and every kResidualSearchFrames after, each time
  // from the best view so far.
  if (tt_alpha && v.view_tolerance > 0 && d.out.framing_best_residual > kFeasibleResidual &&
      (cold || ++d.residual_search_frames >= kResidualSearchFrames)) {
    d.residual_search_frames = 0;
    const Vec2 from = d.roll_aware_taken ? Vec2(d.view_goal->phi, d.view_goal->theta) : Vec2(v.phi, v.theta);
    const bool refine = d.roll_aware_taken && d.view_goal->by_residual;
    const ZeroRollView r = least_residual_view(tt_alpha->first, tt_alpha->second, v.phi, v.theta, v.view_tolerance, v.screen,
                                               model.camera, model.tilt, from, refine ? kRefineStep : kColdResidualStep,
                                               refine ? kRefineIterations : kColdResidualIterations);
    if (r.residual < d.out.framing_best_residual - kRollAwareGain || (refine && r.residual <= d.out.framing_best_residual)) {
      d.view_goal = r;
      d.roll_aware_taken = true;
      d.out.framing_best_residual = r.residual;
      d.goal_memo.warm.reset();
    }
  }
  // A least-residual view that stopped paying off hands back to the implied-roll search.
  if (d.view_goal && d.view_goal->by_residual && !d.roll_aware_taken) d.view_goal->by_residual = false;
  d.out.framing_feasible = d.out.framing_best_residual <= kFeasibleResidual;
}

}  // namespace dronecine::director
