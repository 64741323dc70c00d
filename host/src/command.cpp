#include "command.hpp"

#include "scene_probe.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace host {

std::vector<Command>& commands() {
  static std::vector<Command> all;
  return all;
}

void check(dc_context* ctx, dc_status s, const std::string& what) {
  if (s == DC_OK) return;
  throw HostError(what + " failed (" + dc_status_name(s) + "): " + dc_last_error(ctx));
}

Context::Context() {
  if (dc_abi_version() != DC_ABI_VERSION)
    throw HostError("libdronecine ABI " + std::to_string(dc_abi_version()) + " does not match the host's " +
                    std::to_string(DC_ABI_VERSION));
  if (dc_context_create(&ctx_) != DC_OK) throw HostError("dc_context_create failed");
  // The host's runs are replayable unless a subcommand asks otherwise (--planning async):
  // the library's default, planning on worker threads, depends on the machine's timing.
  dc_director_settings s = dc_default_director_settings();
  s.synchronous = 1;
  check(dc_director_set_settings(ctx_, &s), "dc_director_set_settings");
}

dc_vec3 parse_vec3(const std::string& text, const std::string& option) {
  std::vector<double> v;
  std::stringstream ss(text);
  std::string part;
  while (std::getline(ss, part, ',')) {
    try {
      size_t used = 0;
      v.push_back(std::stod(part, &used));
      if (used != part.size()) throw std::invalid_argument(part);
    } catch (const std::exception&) {
      throw HostError(option + " expects X,Y,Z numbers, got '" + text + "'");
    }
  }
  if (v.size() != 3 || !std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); }))
    throw HostError(option + " expects three finite numbers X,Y,Z, got '" + text + "'");
  return {v[0], v[1], v[2]};
}

dc_vec2 parse_vec2(const std::string& text, const std::string& option) {
  double x, y;
  char comma, rest;
  std::istringstream in(text);
  if (!(in >> x >> comma >> y) || comma != ',' || (in >> rest) || !std::isfinite(x) || !std::isfinite(y))
    throw HostError(option + ": expected X,Y but got '" + text + "'");
  return {x, y};
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, sep);)
    if (!item.empty()) out.push_back(item);
  return out;
}

void load_scene(const Context& ctx, const std::string& path, int up_axis) {
  dc_scene_settings s = dc_default_scene_settings();
  if (up_axis < 0) {
    std::string ext = path.substr(path.find_last_of('.') + 1);
    std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
    up_axis = (ext == "gltf" || ext == "glb" || ext == "fbx") ? DC_UP_Y : DC_UP_Z;
  }
  s.up_axis = up_axis;
  probe_scene_file(path, s);
  ctx.check(dc_scene_load_file(ctx.get(), path.c_str(), &s), "loading scene '" + path + "'");
}

}  // namespace host
