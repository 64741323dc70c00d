#pragma once
// Feasible camera orientation for a hovering drone (paper section 4.1): roll and pitch stay 0
// (a non-zero one sets the drone in motion), so only yaw and the gimbal tilt are free, the
// tilt within the drone's interval. Two solvers:
// - Exact (default, exact_orientation.cpp): every pose that puts one target exactly on its
//   position is found in closed form; if one of them also places the others, it is returned
//   with exact = true. Otherwise a multistart local search returns the least mean error.
// - Algorithm1 (the paper's): from a look-at initialisation, yaw and tilt are corrected
//   alternately by the mean angular error of the targets until both corrections fall below
//   epsilon. It can stop at a wrong fixed point; kept for comparison.
#include <span>
#include <vector>

#include "geometry/camera.hpp"

namespace dronecine::orientation {

using geometry::Vec2;
using geometry::Vec3;

enum class Method : int { Exact = 0, Algorithm1 = 1 };

struct OrientationSettings {
  Method method = Method::Exact;
  // Stop when |delta yaw| and |delta tilt| of an iteration are both below this (radians).
  // 1e-12: the corrections converge linearly, so this reaches double precision on screen.
  double epsilon = 1e-12;
  // Exact: the least-error refinement stops at max(epsilon, 1e-9) rad (finer moves nothing on
  // screen). Iteration cap (Algorithm 1: alternations; Exact: local-search iterations per start); the
  // alternation converges in tens of iterations except for targets near the vertical, where
  // the yaw correction has little grip.
  int max_iterations = 500;
};
void validate(const OrientationSettings& s);

struct Orientation {
  double roll = 0, pitch = 0, yaw = 0, tilt = 0;  // radians; roll and pitch always 0
};

// Screen residual of one target under an orientation.
struct TargetResidual {
  Vec2 screen = Vec2::Zero();  // where the target projects
  bool in_front = false;
  // Distance between projected and desired screen positions (normalised units); a target
  // behind the camera scores kBehindPenalty plus its angle error.
  double screen_error = 0;
  double angle_error = 0;  // radians between the desired view ray and the target direction
};
constexpr double kBehindPenalty = 4.0;  // above any on-screen distance (2 sqrt 2)
// Largest per-target screen error (normalised units) still called exact: a millionth of a
// pixel on a 4K image, well above the 1e-15 rounding of the closed form.
constexpr double kExactTolerance = 1e-9;

struct OrientationResult {
  Orientation orientation;
  std::vector<TargetResidual> residuals;
  double mean_screen_error = 0;          // mean of residuals[i].screen_error
  double initial_mean_screen_error = 0;  // the same for the (clamped) look-at initialisation
  int iterations = 0;
  // The returned pose is where the method stopped by its own criterion (Algorithm 1: both
  // corrections below epsilon; Exact: a closed-form exact pose, or the local search's
  // simplex shrank below epsilon), not an earlier iterate kept for its lower error.
  bool converged = false;
  bool exact = false;  // every target within kExactTolerance of its desired position
  // Exact method with a warm start: the least-error pose came from the one local search
  // started at the warm pose (the multistart did not run).
  bool warm = false;
};

// The previous frame's answer to the same request, for solving it again every frame: the
// targets and the drone move little between frames, so the least-error pose moves little.
struct WarmStart {
  Orientation pose;
  double mean_screen_error = 0;  // what that pose scored then
};
// A warm local search is taken instead of the multistart when it converges to an error no
// more than this above the warm pose's previous one (normalised units, a fifth of the
// feasibility threshold): a jump beyond it means the basin changed under the request. A warm
// search that ended within 0.1 rad of its start stayed in that basin and may rise by up to
// 0.02 (exact_orientation.cpp, kWarmSameBasinSlack): the error is V-shaped near exact poses.
constexpr double kWarmErrorSlack = 0.004;

// The paper's computeInitialOrientation: look along the mean of the unit target directions,
// tilt clamped to the interval. Throws InvalidArgument if a target is at the eye.
Orientation look_at_orientation(const Vec3& eye, std::span<const Vec3> targets, const geometry::TiltInterval& tilt);

std::vector<TargetResidual> residuals(const geometry::CameraModel& cam, const Vec3& eye, const Orientation& o,
                                      std::span<const Vec3> targets, std::span<const Vec2> desired);

double mean_screen_error(const std::vector<TargetResidual>& r);

// For N >= 1 targets with settings.method. Both return the best orientation met (the
// look-at initialisation included), so the mean screen error never exceeds the look-at one.
OrientationResult solve_orientation(const Vec3& eye, std::span<const Vec3> targets, std::span<const Vec2> desired,
                                    const geometry::CameraModel& cam, const geometry::TiltInterval& tilt,
                                    const OrientationSettings& settings = {});

// The same with the previous frame's answer. Exact: the closed form runs first as always (an
// exact pose is exact wherever the search starts); without one, a single local search from
// warm->pose replaces the multistart when it converges within kWarmErrorSlack of
// warm->mean_screen_error, else the full search runs. Algorithm 1 ignores warm (its
// look-at start is part of the method). The caller runs the full search now and then: a
// warm start cannot see another basin becoming the better one.
OrientationResult solve_orientation(const Vec3& eye, std::span<const Vec3> targets, std::span<const Vec2> desired,
                                    const geometry::CameraModel& cam, const geometry::TiltInterval& tilt,
                                    const OrientationSettings& settings, const WarmStart* warm);

// The two solvers behind solve_orientation (inputs already validated).
OrientationResult solve_algorithm1(const Vec3& eye, std::span<const Vec3> targets, std::span<const Vec2> desired,
                                   const geometry::CameraModel& cam, const geometry::TiltInterval& tilt,
                                   const OrientationSettings& settings);
OrientationResult solve_exact(const Vec3& eye, std::span<const Vec3> targets, std::span<const Vec2> desired,
                              const geometry::CameraModel& cam, const geometry::TiltInterval& tilt,
                              const OrientationSettings& settings, const WarmStart* warm = nullptr);

}  // namespace dronecine::orientation
