#pragma once
// Scenario files (JSON, see samples/scenarios/README.md): scene, obstacles, shots, outputs.
// Paths inside a scenario are relative to the scenario file.
#include <nlohmann/json.hpp>

#include <string>

#include "command.hpp"

namespace host {

struct Scenario {
  std::string path;       // the scenario file
  std::string directory;  // its folder, for relative paths
  nlohmann::json doc;
  std::string resolve(const std::string& relative) const;
};

// Throws HostError naming the file and the JSON problem.
Scenario load_scenario(const std::string& path);
// Loads the scenario's scene into ctx (file, up_axis, floor/ceiling, margin).
void load_scenario_scene(const Context& ctx, const Scenario& sc);
// Reads an [x, y, z] array; throws HostError naming `where`.
dc_vec3 json_vec3(const nlohmann::json& j, const std::string& where);

}  // namespace host
