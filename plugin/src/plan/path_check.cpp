// Validation of a planned path against the current dynamic obstacles and caller regions: the
// roadmap guarantees static safety, so only what moved since planning is checked.
#include "plan/planner.hpp"
#include "scene/scene.hpp"

namespace dronecine::plan {

PathValidity check_path(const PlanInputs& in, const Path& path) {
  in.tags.update(in.map, in.scene.obstacles());
  const double dr = in.map.params().drone_radius;
  auto blocked = [&](int32_t node) { return node >= 0 && (in.tags.flags(node) & roadmap::kBlocked) != 0; };
  PathValidity v;
  for (size_t i = 0; i + 1 < path.points.size(); ++i) {
    if (blocked(path.nodes[i]) || blocked(path.nodes[i + 1]) ||
        !in.tags.segment_clear(in.scene.obstacles(), path.points[i], path.points[i + 1], dr)) {
      v.valid = false;
      v.first_bad_segment = static_cast<int32_t>(i);
      return v;
    }
  }
  return v;
}

}  // namespace dronecine::plan
