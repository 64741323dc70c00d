#pragma once
// What a failed plan means, in the user's words: "invalid start: (1, 2, 3) is inside
// obstacle 0" instead of the bare status name.
#include <string>
#include <vector>

#include "command.hpp"

namespace host {

// The status name, and for an invalid start or goal the reason found at `point` for a drone
// of `radius`: outside the bounds, inside or too close to static geometry or an obstacle,
// named by its place in `obstacles` (the scenario's order) when it is there.
std::string explain_plan_status(const Context& ctx, int32_t status, const dc_vec3& point, double radius,
                                const std::vector<dc_obstacle_id>& obstacles = {});

}  // namespace host
