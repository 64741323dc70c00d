#pragma once
// How a host subcommand lets the director plan: synchronous (inside dc_step, the same run on
// every machine) or on the library's worker threads (dc_step never waits, as in an engine).
#include <string>

#include <nlohmann/json.hpp>

#include "command.hpp"

namespace host {

struct PlanningOption {
  std::string mode;  // "sync", "async" or "lockstep" (async, waiting for the workers before each step)
  int threads = 1;   // worker threads in async mode
  bool from_motion = false;  // --plan-from-motion: dc_director_settings.plan_from_motion
};

// --planning sync|async|lockstep and --planner-threads N, with the subcommand's default mode.
void add_planning_options(CLI::App& app, PlanningOption& o, const std::string& default_mode);
// Applies o to the context's director; a HostError names a bad value.
void apply_planning(const Context& ctx, const PlanningOption& o);
// The scenario's "director" object (validated by the schema first): its settings on the
// context's director, the others kept.
void apply_scenario_director(const Context& ctx, const nlohmann::json& doc);
// --anticipation S: the anticipation horizon, over the scenario's (negative: not given).
void add_anticipation_option(CLI::App& app, double& horizon);
void apply_anticipation(const Context& ctx, double horizon);

}  // namespace host
