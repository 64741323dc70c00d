#pragma once
// Host helpers shared by the roadmap, plan and evaluate commands: scene loading for flight,
// a roadmap build with a terminal progress bar, and array fetches.
#include <string>
#include <vector>

#include "command.hpp"

namespace host {

struct RoadmapOptions {
  std::string scene;
  std::string cache;  // empty: <scene>.dcrm beside the scene; "none": no cache
  double floor_z = 0.0;
  uint64_t seed = 1;
  double drone_radius = 0.35;
  int threads = 2;
  bool quiet = false;
};

void add_roadmap_options(CLI::App& app, RoadmapOptions& o);
// Loads the scene (floor at floor_z), builds or loads the roadmap, prints the cache message.
void prepare_roadmap(const Context& ctx, const RoadmapOptions& o);
// Builds or loads the loaded scene's roadmap (cache: a path, or empty for none) with a
// progress bar on a terminal; returns the cache message.
std::string build_roadmap(const Context& ctx, const dc_roadmap_settings& settings, const std::string& cache, bool quiet);

std::vector<dc_sphere> roadmap_spheres(const Context& ctx);
std::vector<dc_portal> roadmap_nodes(const Context& ctx);
std::vector<dc_roadmap_edge> roadmap_edges(const Context& ctx);

}  // namespace host
