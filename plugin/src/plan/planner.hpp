#pragma once
// Framing-mode (paper 6.1) and sketch-mode (paper 6.2) planning on the sphere roadmap, and
// the Euclidean shortest path of Oskam et al. for comparison. A Planner owns the search
// workspaces so repeated plans allocate nothing; one planner serves one thread at a time.
#include <array>
#include <optional>
#include <vector>

#include "plan/astar.hpp"
#include "plan/endpoints.hpp"
#include "plan/framing_space.hpp"
#include "plan/path.hpp"
#include "plan/sketch_space.hpp"

namespace dronecine::plan {

enum class Metric : int {
  Tau = 0,        // arc length [1 + w_o O] D_tau in (alpha, phi, theta, z), paper 6.1
  Euclidean = 1,  // arc length [1 + w_o O] |p_i - p_j|, Oskam et al. 2009
};

struct FramingRequest {
  Vec3 start = Vec3::Zero();  // metres, world frame: drone centres
  Vec3 goal = Vec3::Zero();
  Metric metric = Metric::Tau;
  int target_count = 2;  // 1 or 2
  Vec3 target_a = Vec3::Zero();
  Vec3 target_b = Vec3::Zero();
  double target_yaw = 0;         // one target: facing direction, radians (0 faces +Y)
  double safety_distance = 1.0;  // d_S of the Drone Toric Space, metres
  // w_o in [0,1]; 0.5 makes a fully occluded arc cost 1.5x its length, enough to go round
  // an occluder without detours the framing would notice.
  double occlusion_weight = 0.5;
  std::optional<roadmap::MotionState> motion;  // tags unreachable nodes for this plan
  int64_t max_expansions = 500000;             // beyond: Timeout (deterministic, no clock)
};

struct SketchRequest {
  // The sketch is resampled at this spacing so an index step means a fixed distance; 1 m is
  // about the spacing of portals, finer only multiplies virtual nodes.
  double resample_step = 1.0;
  // W of the paper: successors advance 1..W indices (W * step = 6 m covers the longest
  // portal-to-portal edge of a 2 m sphere with margin, yet keeps loops longer than 6 m).
  int32_t window = 6;
  std::optional<roadmap::MotionState> motion;
  int64_t max_expansions = 2000000;
};

// Checks a request; throws Error(InvalidArgument) naming the field.
void check_request(const FramingRequest& r);
void check_request(const SketchRequest& r);
std::vector<Vec3> resample_sketch(const std::vector<Vec3>& sketch, double step);

class Planner {
 public:
  Path plan_framing(const PlanInputs& in, const FramingRequest& req);
  Path plan_sketch(const PlanInputs& in, const std::vector<Vec3>& sketch, const SketchRequest& req);

 private:
  // Framing: search states, tau coordinates and arc spheres in one record per node.
  // The tau coordinates (alpha, phi, theta, z) of a node are kept across plans: valid while
  // the node's tau_valid == tau_stamp_, and the stamp changes with the targets (count, A, B
  // or A's yaw, d_S, compared bit for bit) and with the roadmap instance. Start and goal
  // (the last two entries) are recomputed every plan.
  FramingSpace fs_;
  SketchSpace sketch_;
  using TauKey = std::array<double, 10>;
  TauKey tau_key_{};
  bool tau_key_set_ = false;
  uint32_t tau_stamp_ = 0;
  std::vector<uint32_t> goal_mark_;
  std::vector<double> goal_link_;
  std::vector<int32_t> goal_link_sphere_;
  uint32_t goal_stamp_ = 0;

  friend class FramingSearch;
  friend class SketchSearch;
};

// Re-checks a planned path against the current obstacles and regions (the roadmap tags must
// be up to date). first_bad_segment is the first segment (points i to i+1) no longer safe.
struct PathValidity {
  bool valid = true;
  int32_t first_bad_segment = -1;
};
PathValidity check_path(const PlanInputs& in, const Path& path);
// The same check without tags: each path node's portal and each segment tested against the
// regions (normalised, as Tags::set_regions leaves them) and the obstacles directly. A portal
// lies inside its spheres, so it is blocked exactly when the tags would block it; this costs
// O(path x regions) where re-tagging costs a pass over the roadmap's spheres and portals.
PathValidity check_path(const roadmap::Roadmap& map, const std::vector<roadmap::ConvexRegion>& regions,
                        const scene::Scene& scene, const Path& path);

}  // namespace dronecine::plan
