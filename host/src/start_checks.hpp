#pragma once
// A drone must start where it can fly: inside the scene's flight volume and clear of static
// geometry and obstacles by its radius. The scenario is refused otherwise, naming the drone
// and what it starts in, instead of flying a run with no plans.
#include <nlohmann/json.hpp>

#include <string>

#include "command.hpp"

namespace host {

// Before any obstacle is added: bounds and static geometry.
void check_starts_static(const Context& ctx, const nlohmann::json& doc, const std::string& file);
// After obstacle `index` (of "obstacles") was added at its time-0 pose: does it cover a start?
void check_starts_obstacle(const Context& ctx, const nlohmann::json& doc, const std::string& file, int index);

}  // namespace host
