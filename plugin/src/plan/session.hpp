#pragma once
// The roadmap and planning state of one dc_context: the roadmap, its per-frame tags, the
// planner workspaces and the last plan of each kind (the C ABI hands out pointers into them,
// valid until the next mutating call).
#include <memory>
#include <string>

#include "plan/planner.hpp"
#include "roadmap/dynamic_tags.hpp"
#include "roadmap/roadmap.hpp"
#include "roadmap/roadmap_cache.hpp"

namespace dronecine::plan {

enum class PathKind : int { Framing = 0, Sketch = 1 };

struct Session {
  // Shared: asynchronous plans keep the roadmap they started on alive when it is replaced.
  std::shared_ptr<const roadmap::Roadmap> map;
  roadmap::Tags tags;
  Planner planner;
  roadmap::CacheOutcome cache_outcome = roadmap::CacheOutcome::NotUsed;
  std::string cache_message;
  double build_seconds = 0;
  Path last[2];  // indexed by PathKind
};

}  // namespace dronecine::plan
