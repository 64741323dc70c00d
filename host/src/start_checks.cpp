#include "start_checks.hpp"

#include <cstdio>

namespace host {

namespace {

struct Start {
  std::string name;
  dc_vec3 p;
  double radius;
};

std::vector<Start> starts_of(const nlohmann::json& doc) {
  std::vector<Start> out;
  const dc_drone_settings defaults = dc_default_drone_settings();
  const auto& drones = doc.value("drones", nlohmann::json::array());
  for (size_t i = 0; i < drones.size(); ++i) {
    const auto& d = drones[i];
    const auto& s = d.at("start");  // validated: three numbers
    out.push_back({d.value("name", "drone" + std::to_string(i)), {s[0].get<double>(), s[1].get<double>(), s[2].get<double>()},
                   d.value("radius", defaults.radius)});
  }
  return out;
}

std::string where(const Start& s) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "drone '%s' start (%.3g, %.3g, %.3g)", s.name.c_str(), s.p.x, s.p.y, s.p.z);
  return buf;
}

double clearance(const Context& ctx, const dc_vec3& p) {
  double d = 0;
  ctx.check(dc_scene_clearance(ctx.get(), p, &d, nullptr), "dc_scene_clearance");
  return d;
}

}  // namespace

void check_starts_static(const Context& ctx, const nlohmann::json& doc, const std::string& file) {
  dc_scene_info info{};
  info.size = sizeof info;
  ctx.check(dc_scene_get_info(ctx.get(), &info), "dc_scene_get_info");
  for (const Start& s : starts_of(doc)) {
    const bool inside = s.p.x >= info.bounds_min.x && s.p.x <= info.bounds_max.x && s.p.y >= info.bounds_min.y &&
                        s.p.y <= info.bounds_max.y && s.p.z >= info.bounds_min.z && s.p.z <= info.bounds_max.z;
    char box[200];
    std::snprintf(box, sizeof box, "(%.3g, %.3g, %.3g) .. (%.3g, %.3g, %.3g)", info.bounds_min.x, info.bounds_min.y,
                  info.bounds_min.z, info.bounds_max.x, info.bounds_max.y, info.bounds_max.z);
    if (!inside) throw HostError("scenario '" + file + "': " + where(s) + " is outside the scene bounds " + box);
    const double c = clearance(ctx, s.p);
    if (c < s.radius) {
      char why[120];
      std::snprintf(why, sizeof why, " is inside static geometry (clearance %.2f m < radius %.2f m)", c, s.radius);
      throw HostError("scenario '" + file + "': " + where(s) + why);
    }
  }
}

void check_starts_obstacle(const Context& ctx, const nlohmann::json& doc, const std::string& file, int index) {
  for (const Start& s : starts_of(doc)) {
    const double c = clearance(ctx, s.p);
    if (c < s.radius) {
      char why[140];
      std::snprintf(why, sizeof why, " is inside obstacle %d at t = 0 (clearance %.2f m < radius %.2f m)", index, c, s.radius);
      throw HostError("scenario '" + file + "': " + where(s) + why);
    }
  }
}

}  // namespace host
