#pragma once
// Framing instances (section 7.1): the region of drone positions that gives a framing for the
// targets' current poses, as a box of (alpha, phi, theta) in the Drone Toric Space.
#include <array>
#include <optional>
#include <vector>

#include "framing/framing_library.hpp"
#include "geometry/camera.hpp"
#include "toric/drone_toric_space.hpp"

namespace dronecine::coordinate {

using geometry::Vec3;

struct TargetPose {
  Vec3 position = Vec3::Zero();  // the framed point (head), world frame
  double yaw = 0;                // facing direction, radians (0 faces +Y)
};

class FramingInstance {
 public:
  // targets[0] = A, targets[1] = B (ignored for one-target framings on A).
  FramingInstance(const framing::Framing& f, const std::array<TargetPose, 2>& targets, double d_s);

  const framing::Framing& framing() const { return framing_; }
  // World position of normalised box coordinates u in [0,1]^3 (alpha, phi, theta).
  Vec3 at(const Vec3& u) const;
  Vec3 centre() const { return at(Vec3::Constant(0.5)); }
  // The 8 corners in world space, corner k has u = (k & 1, k >> 1 & 1, k >> 2 & 1).
  std::array<Vec3, 8> corners() const;
  // Does a world point lie inside the region (converted back to DTS coordinates)?
  bool contains(const Vec3& p) const;
  // DTS coordinate of u; two-target alpha squeezed under the largest feasible alpha.
  toric::DtsCoord coord(const Vec3& u) const;

 private:
  framing::Framing framing_;
  std::array<TargetPose, 2> targets_;
  double d_s_;
};

enum class Visibility : int { NotVisible = 0, Partial = 1, Full = 2 };

// Region vs frustum by dichotomous search along the 12 edges of the DTS box (section 7.2):
// each edge is split at its frustum crossings (bisection to `tolerance` in u), and the
// region is fully visible if every edge lies inside, not visible if none of it does.
struct RegionVisibility {
  Visibility visibility = Visibility::NotVisible;
  double inside_fraction = 0;  // fraction of edge length inside the frustum
};
// quick: first try a bounding sphere of the region against the planes (same answer, cheaper).
RegionVisibility classify(const FramingInstance& region, const geometry::Frustum& frustum, double tolerance = 1e-3,
                          bool quick = true);

// Centre (u coordinates) of the largest part of the region outside the frustum, found on a
// regular grid of samples in u; nullopt when no sample is outside.
std::optional<Vec3> largest_free_part(const FramingInstance& region, const geometry::Frustum& frustum, int samples_per_axis = 5);

// The world points classify and largest_free_part test against a frustum: the edge samples
// (12 edges x kEdgeSamples + 1 points, the u values classify uses) and the 5^3 grid of
// largest_free_part. The DTS mapping is what costs in both; a region that moved rigidly (both
// targets by the same vector, no turn) is these points moved by that vector, so the next
// frame's problem tests them against the master's frustum again without mapping anything.
struct RegionSamples {
  std::vector<Vec3> edges;
  std::vector<Vec3> grid;
  int grid_n = 5;
};
RegionSamples sample_region(const FramingInstance& region, int samples_per_axis = 5);
RegionSamples translated(const RegionSamples& s, const Vec3& by);
// classify(region, frustum).visibility and largest_free_part(region, frustum) from the
// region's samples: the same answers (classify's visibility depends on its edge samples
// alone; its bisection only refines inside_fraction).
Visibility visibility_of(const RegionSamples& s, const geometry::Frustum& frustum);
std::optional<Vec3> largest_free_part(const RegionSamples& s, const geometry::Frustum& frustum);

}  // namespace dronecine::coordinate
