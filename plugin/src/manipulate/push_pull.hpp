#pragma once
// Push/pull collision avoidance (paper section 5.1). The desired viewpoint is slid along the
// half-line H from the manipulated target through it; the drone goes to the free point of H
// closest to where it was, or stays put when H has no free point.
#include <optional>
#include <span>
#include <vector>

#include "geometry/types.hpp"
#include "scene/scene.hpp"

namespace dronecine::manipulate {

using geometry::Vec2;
using geometry::Vec3;

struct Clearances {
  double drone_radius = 0.3;  // metres: the drone's bounding sphere against geometry and bounds
  double d_s = 1.0;           // metres: the safety distance to every target
  // Extra metres kept free beyond radius and d_S, so a point found free stays free when it is
  // re-checked with the scene's own (FCL) queries after rounding.
  double margin = 1e-3;
  // Step through blocked stretches (metres): gaps of free space thinner than this are ignored.
  // At most 2 * margin, which is what makes joining free points this close sound.
  double min_step = 2e-3;
};

void validate(const Clearances& c);

// Signed free margin of a drone at p: >= 0 iff the drone sphere misses geometry, obstacles and
// the bounds, and p is at least d_S from every target (margins included). It is 1-Lipschitz,
// which is what lets the search below skip blocked stretches safely.
double free_margin(const scene::Scene& sc, std::span<const Vec3> targets, const Clearances& c, const Vec3& p);

// Every free interval [t0, t1] of origin + t * dir (dir unit, t >= 0) inside the bounds, in
// increasing t. Each point of each interval has free_margin >= 0.
std::vector<Vec2> free_segments(const scene::Scene& sc, std::span<const Vec3> targets, const Clearances& c,
                                const Vec3& origin, const Vec3& dir);

enum class PushPull : int { Unchanged = 0, Pushed = 1, Blocked = 2 };

struct PushPullResult {
  Vec3 position;
  PushPull outcome = PushPull::Unchanged;  // Unchanged: the desired point was free
};

// The desired point if it is free; otherwise the free point of the half-line from origin
// through desired closest to previous; otherwise previous (Blocked).
PushPullResult push_pull(const scene::Scene& sc, std::span<const Vec3> targets, const Clearances& c,
                         const Vec3& origin, const Vec3& desired, const Vec3& previous);

}  // namespace dronecine::manipulate
