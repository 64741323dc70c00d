#pragma once
// C-typed copies of the last plans, so dc_plan_result can point into memory the context owns.
#include <string>
#include <vector>

#include "dronecine/dronecine.h"

namespace dronecine::api {

struct PlanBuffers {
  std::vector<dc_vec3> points;
  std::vector<dc_portal> portals;
  std::vector<int32_t> nodes;
  std::vector<int32_t> sketch_index;
};

struct RoadmapBuffers {
  PlanBuffers plans[2];  // indexed by dc_path_kind
  std::string cache_message;
};

}  // namespace dronecine::api
