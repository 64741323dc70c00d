#pragma once
// The safety section of a run's report: per drone and per hazard kind (static geometry,
// obstacles, drones, bounds, regions, targets) the ticks spent inside the drone's radius
// (contact) and inside radius + margin, and the smallest clearance, from the clearances
// dc_step reports at the tracked (simulated or measured) position.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "run_loop.hpp"

namespace host {

// The scenario's optional "safety": {"margin": m, "horizon": s, "brake_fraction": f,
// "target_radius": m, "filter": true} into dc_safety_set.
void apply_scenario_safety(const Context& ctx, const nlohmann::json& doc);

const char* hazard_name(int kind);
// The run's tally of drone d, streamed as its samples came (SampleLog::safety).
const SafetyTally& tally_safety(const RunDrone& d);
nlohmann::json safety_json(const SafetyTally& t);
// "min clearance 0.41 m (obstacles), 0 ticks inside radius, 3 inside radius + margin"
std::string safety_line(const SafetyTally& t);

}  // namespace host
