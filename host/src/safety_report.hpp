#pragma once
// The safety section of a run's report: per drone and per hazard kind (static geometry,
// obstacles, drones, bounds, regions, targets) the ticks spent inside the drone's radius
// (contact) and inside radius + margin, and the smallest clearance, from the clearances
// dc_step reports at the tracked (simulated or measured) position.
#include <array>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "run_loop.hpp"

namespace host {

// `run` exits with this status when any drone was ever inside its radius (docs/host.md).
constexpr int kExitContact = 3;

struct SafetyKindTally {
  int under_radius = 0;   // ticks with clearance < radius (contact)
  int under_margin = 0;   // ticks with clearance < radius + margin
  double min_clearance = INFINITY;  // m, centre to surface
};

struct SafetyTally {
  std::array<SafetyKindTally, DC_HAZARD_KIND_COUNT> kind{};
  int ticks = 0, filtered = 0, dodging = 0, escaping = 0;
  double radius = 0, margin = 0;
  int contact_ticks() const;        // ticks under the radius against anything
  double min_clearance() const;     // over every kind
  int worst_kind() const;           // kind of the smallest clearance, -1 none
};

// The scenario's optional "safety": {"margin": m, "horizon": s, "brake_fraction": f,
// "target_radius": m, "filter": true} into dc_safety_set.
void apply_scenario_safety(const Context& ctx, const nlohmann::json& doc);

const char* hazard_name(int kind);
SafetyTally tally_safety(const RunDrone& d, double margin);
nlohmann::json safety_json(const SafetyTally& t);
// "min clearance 0.41 m (obstacles), 0 ticks inside radius, 3 inside radius + margin"
std::string safety_line(const SafetyTally& t);

}  // namespace host
