#include "safety_report.hpp"

#include <cmath>
#include <cstdio>

namespace host {

void apply_scenario_safety(const Context& ctx, const nlohmann::json& doc) {
  if (!doc.contains("safety")) return;
  const auto& j = doc["safety"];
  if (!j.is_object()) throw HostError("scenario \"safety\" must be an object, got " + j.dump());
  dc_safety_settings s = dc_default_safety_settings();
  for (const auto& [key, value] : j.items()) {
    if (key == "filter") {
      if (!value.is_boolean()) throw HostError("scenario \"safety.filter\" must be true or false, got " + value.dump());
      s.filter = value.get<bool>() ? 1 : 0;
      continue;
    }
    double* field = key == "margin" ? &s.margin : key == "horizon" ? &s.horizon : key == "brake_fraction" ? &s.brake_fraction
                  : key == "target_radius" ? &s.target_radius : nullptr;
    if (!field) throw HostError("scenario \"safety\" has an unknown key \"" + key + "\" (margin, horizon, brake_fraction, target_radius, filter)");
    if (!value.is_number()) throw HostError("scenario \"safety." + key + "\" must be a number, got " + value.dump());
    *field = value.get<double>();
  }
  ctx.check(dc_safety_set(ctx.get(), &s), "scenario \"safety\"");
}

const char* hazard_name(int kind) {
  static const char* names[DC_HAZARD_KIND_COUNT] = {"static", "obstacles", "drones", "bounds", "regions", "targets"};
  return kind >= 0 && kind < DC_HAZARD_KIND_COUNT ? names[kind] : "none";
}

int SafetyTally::contact_ticks() const {
  int n = 0;
  for (const auto& k : kind) n = std::max(n, k.under_radius);
  return n;
}

double SafetyTally::min_clearance() const {
  double m = INFINITY;
  for (const auto& k : kind) m = std::min(m, k.min_clearance);
  return m;
}

int SafetyTally::worst_kind() const {
  int w = -1;
  for (int i = 0; i < DC_HAZARD_KIND_COUNT; ++i)
    if (std::isfinite(kind[i].min_clearance) && (w < 0 || kind[i].min_clearance < kind[w].min_clearance)) w = i;
  return w;
}

void SafetyTally::add(const dc_drone_output& out) {
  ++ticks;
  filtered += (out.safety_flags & DC_SAFETY_FILTERED) != 0;
  dodging += (out.safety_flags & DC_SAFETY_DODGING) != 0;
  escaping += (out.safety_flags & DC_SAFETY_ESCAPING) != 0;
  for (int k = 0; k < DC_HAZARD_KIND_COUNT; ++k) {
    const double c = out.clearance[k];
    auto& tk = kind[k];
    tk.min_clearance = std::min(tk.min_clearance, c);
    tk.under_radius += c < radius;
    tk.under_margin += c < radius + margin;
  }
}

const SafetyTally& tally_safety(const RunDrone& d) { return d.samples.safety; }

nlohmann::json safety_json(const SafetyTally& t) {
  nlohmann::json kinds = nlohmann::json::object();
  for (int k = 0; k < DC_HAZARD_KIND_COUNT; ++k) {
    const auto& tk = t.kind[k];
    kinds[hazard_name(k)] = {{"ticks_under_radius", tk.under_radius},
                             {"ticks_under_radius_plus_margin", tk.under_margin},
                             // null: nothing of this kind in the scene
                             {"min_clearance_m", std::isfinite(tk.min_clearance) ? nlohmann::json(tk.min_clearance) : nlohmann::json()}};
  }
  const double m = t.min_clearance();
  return {{"radius_m", t.radius},
          {"margin_m", t.margin},
          {"ticks", t.ticks},
          {"contact_ticks", t.contact_ticks()},
          {"min_clearance_m", std::isfinite(m) ? nlohmann::json(m) : nlohmann::json()},
          {"nearest_kind", hazard_name(t.worst_kind())},
          {"ticks_filtered", t.filtered},
          {"ticks_dodging", t.dodging},
          {"ticks_escaping", t.escaping},
          {"kinds", kinds}};
}

std::string safety_line(const SafetyTally& t) {
  int under_margin = 0;
  for (const auto& k : t.kind) under_margin = std::max(under_margin, k.under_margin);
  char buf[200];
  std::snprintf(buf, sizeof buf, "min clearance %.3f m (%s, radius %.2f), %d ticks inside radius, %d inside radius + margin%s",
                t.min_clearance(), hazard_name(t.worst_kind()), t.radius, t.contact_ticks(), under_margin,
                t.contact_ticks() > 0 ? "  ** CONTACT **" : "");
  return buf;
}

}  // namespace host
