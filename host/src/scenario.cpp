#include "scenario.hpp"

#include "scene_probe.hpp"

#include <filesystem>
#include <fstream>

namespace host {

std::string Scenario::resolve(const std::string& relative) const {
  std::filesystem::path p(relative);
  return p.is_absolute() ? relative : (std::filesystem::path(directory) / p).lexically_normal().string();
}

Scenario load_scenario(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw HostError("cannot open scenario '" + path + "'");
  Scenario sc;
  sc.path = path;
  sc.directory = std::filesystem::absolute(path).parent_path().string();
  try {
    sc.doc = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw HostError("scenario '" + path + "' is not valid JSON: " + e.what());
  }
  if (!sc.doc.is_object() || !sc.doc.contains("scene") || !sc.doc["scene"].is_object() ||
      !sc.doc["scene"].contains("file"))
    throw HostError("scenario '" + path + "' needs a \"scene\": {\"file\": ...} object");
  return sc;
}

dc_vec3 json_vec3(const nlohmann::json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 3 || !j[0].is_number() || !j[1].is_number() || !j[2].is_number())
    throw HostError(where + " must be an array of three numbers, got " + j.dump());
  return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
}

void load_scenario_scene(const Context& ctx, const Scenario& sc) {
  const auto& s = sc.doc["scene"];
  dc_scene_settings set = dc_default_scene_settings();
  try {
    const std::string file = sc.resolve(s.at("file").get<std::string>());
    std::string ext = file.substr(file.find_last_of('.') + 1);
    set.up_axis = s.value("up_axis", std::string(ext == "gltf" || ext == "glb" || ext == "fbx" ? "y" : "z")) == "y" ? DC_UP_Y : DC_UP_Z;
    set.scale = s.value("scale", 1.0);
    if (s.contains("floor_z")) { set.has_floor = 1; set.floor_z = s["floor_z"].get<double>(); }
    if (s.contains("ceiling_z")) { set.has_ceiling = 1; set.ceiling_z = s["ceiling_z"].get<double>(); }
    set.bounds_margin = s.value("bounds_margin", 0.0);
    probe_scene_file(file, set);
    ctx.check(dc_scene_load_file(ctx.get(), file.c_str(), &set), "loading scene '" + file + "'");
  } catch (const nlohmann::json::exception& e) {
    throw HostError("scenario '" + sc.path + "': bad \"scene\" entry: " + e.what());
  }
}

}  // namespace host
