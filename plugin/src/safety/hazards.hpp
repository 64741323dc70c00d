#pragma once
// Everything a drone must stay clear of, seen from one point: static geometry (FCL nearest
// points), dynamic obstacles with their velocity, other drones, the flight bounds, the caller's
// no-fly regions and the actors. Each hazard is a nearest point: a unit normal from it towards
// the drone, the gap (centre to surface) and the velocity the point moves with.
#include <array>
#include <cstdint>
#include <vector>

#include "geometry/types.hpp"
#include "roadmap/dynamic_tags.hpp"
#include "safety/safety_settings.hpp"

namespace dronecine::scene {
class Scene;
class StaticClearanceCache;
}

namespace dronecine::safety {

using geometry::Vec3;

enum class HazardKind : int { Static = 0, Obstacle = 1, Drone = 2, Bounds = 3, Region = 4, Target = 5 };
constexpr int kHazardKinds = 6;
const char* hazard_kind_name(HazardKind k);

struct Hazard {
  HazardKind kind = HazardKind::Static;
  Vec3 normal = Vec3::UnitZ();    // unit, from the hazard towards the drone
  double gap = 0;                 // m from the drone's centre to the hazard's surface (< 0 inside)
  Vec3 velocity = Vec3::Zero();   // m/s of the hazard's nearest point, world frame
  int32_t index = -1;             // obstacle or drone slot index, region index; -1 otherwise
  // s ahead: 0 for the nearest point now; > 0 for a predicted closest approach (normal and gap
  // then describe that moment, with the drone and the hazard both at their present velocity).
  double time = 0;
  // A predicted closest approach of an obstacle seen as a way out over its top: normal +z, gap
  // the drone's height above the top (< 0 below it) when the prop's footprint arrives. An
  // alternative to the sideways one, taken only when that is blocked or out of reach
  // (safety_filter.cpp; stress seed 1 episode 351).
  bool over = false;
  // A sideways closest approach whose way out (the drone moved along the normal until radius +
  // margin clear of the hazard) ends inside radius + margin of static geometry, the bounds or a
  // caller region: a way out into a wall is none (prediction.cpp).
  bool side_blocked = false;
};

struct Mover {  // another drone or an actor
  Vec3 position = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();
  double radius = 0;
  int32_t index = -1;
};

struct Surroundings {
  const scene::Scene* scene = nullptr;       // static geometry, obstacles, bounds (may be null)
  // The asking drone's memo of static-clearance queries (same answers as the scene's, exact;
  // may be null). Not thread-safe: only where the drone's owner runs.
  scene::StaticClearanceCache* static_cache = nullptr;
  std::vector<Mover> drones;                 // every other drone
  std::vector<Mover> targets;                // actors: framed point (head) and velocity
  std::vector<roadmap::ConvexRegion> regions;  // the caller's no-fly regions
  double floor_z = 0;                        // where actors stand
  double target_radius = 0.3;                // m, an actor's body (SafetySettings::target_radius)
  // Whether predictions include the actors. A framing drone's goal moves with them (it is
  // placed by them, beyond its safety distance), so a fixed-point prediction would dodge every
  // step towards the shot; a hovering or sketching drone stays put while an actor walks in.
  bool predict_targets = true;
};

// Surface distance from p to an actor standing with its framed point (head) at `head`: a
// vertical capsule of `radius` from the head down to the floor.
double actor_gap(const Vec3& head, double floor_z, double radius, const Vec3& p);

// Hazards seen from p whose gap is below `reach` (m); a second static nearest point is taken
// from p + lookahead, so a drone flying into a corner sees both walls.
std::vector<Hazard> hazards_at(const Surroundings& s, const Vec3& p, const Vec3& lookahead, double reach,
                               const SafetySettings& settings);

// Per kind, the smallest gap (m, surface distance from the drone's centre); +inf when none.
using KindGaps = std::array<double, kHazardKinds>;
KindGaps min_gaps(const std::vector<Hazard>& hazards);

}  // namespace dronecine::safety
