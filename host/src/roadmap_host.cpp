#include "roadmap_host.hpp"

#include "scene_probe.hpp"

#include <unistd.h>

#include <cstdio>

namespace host {
namespace {

struct Bar {
  bool quiet;
  int last_percent = -1;
  std::string phase;
};

int32_t draw_bar(double f, const char* phase, void* user) {
  auto* bar = static_cast<Bar*>(user);
  const int percent = static_cast<int>(100 * f);
  if (bar->quiet || (percent == bar->last_percent && phase == bar->phase)) return 0;
  const bool finished = percent == 100 && bar->last_percent != 100;
  bar->last_percent = percent;
  bar->phase = phase;
  const int width = 40, filled = static_cast<int>(f * width + 0.5);
  std::fprintf(stderr, "\r%-10s [%.*s%*s] %3.0f%%", phase, filled, "########################################",
               width - filled, "", 100 * f);
  if (finished) std::fputc('\n', stderr);
  std::fflush(stderr);
  return 0;
}

template <typename T, typename F>
std::vector<T> fetch(const Context& ctx, F&& get, const char* what) {
  int32_t n = 0;
  get(ctx.get(), nullptr, 0, &n);
  dc_last_error(ctx.get());  // the size query reports DC_ERROR_CAPACITY by design
  std::vector<T> out(n);
  if (n > 0) ctx.check(get(ctx.get(), out.data(), n, &n), what);
  return out;
}

}  // namespace

void add_roadmap_options(CLI::App& app, RoadmapOptions& o) {
  app.add_option("scene", o.scene, "scene file (OBJ, glTF, ...)")->required();
  app.add_option("--cache", o.cache, "roadmap cache file (default: SCENE.dcrm; 'none' disables it)");
  app.add_option("--floor", o.floor_z, "floor height in metres (sample scenes: 0)");
  app.add_option("--seed", o.seed, "sampling seed");
  app.add_option("--drone-radius", o.drone_radius, "drone radius in metres");
  app.add_option("--threads", o.threads, "worker threads");
  app.add_flag("--quiet", o.quiet, "no progress bar");
}

void prepare_roadmap(const Context& ctx, const RoadmapOptions& o) {
  dc_scene_settings s = dc_default_scene_settings();
  const std::string ext = o.scene.substr(o.scene.find_last_of('.') + 1);
  s.up_axis = (ext == "gltf" || ext == "glb" || ext == "fbx") ? DC_UP_Y : DC_UP_Z;
  s.has_floor = 1;
  s.floor_z = o.floor_z;
  probe_scene_file(o.scene, s);
  ctx.check(dc_scene_load_file(ctx.get(), o.scene.c_str(), &s), "loading scene '" + o.scene + "'");
  dc_roadmap_settings rs = dc_default_roadmap_settings();
  rs.seed = o.seed;
  rs.drone_radius = o.drone_radius;
  rs.threads = o.threads;
  const std::string cache = o.cache.empty() ? o.scene + ".dcrm" : o.cache;
  const std::string msg = build_roadmap(ctx, rs, cache == "none" ? "" : cache, o.quiet);
  if (!o.quiet) std::fprintf(stderr, "%s\n", msg.c_str());
}

std::string build_roadmap(const Context& ctx, const dc_roadmap_settings& settings, const std::string& cache, bool quiet) {
  // A log file gets no bar, only the caller's summary line.
  Bar bar{quiet || !::isatty(STDERR_FILENO), -1, {}};
  ctx.check(dc_roadmap_build(ctx.get(), &settings, cache.empty() ? nullptr : cache.c_str(), draw_bar, &bar),
            "building the roadmap");
  const char* msg = nullptr;
  ctx.check(dc_roadmap_cache_message(ctx.get(), &msg), "dc_roadmap_cache_message");
  return msg ? msg : "";
}

std::vector<dc_sphere> roadmap_spheres(const Context& ctx) {
  return fetch<dc_sphere>(ctx, dc_roadmap_get_spheres, "dc_roadmap_get_spheres");
}
std::vector<dc_portal> roadmap_nodes(const Context& ctx) {
  return fetch<dc_portal>(ctx, dc_roadmap_get_nodes, "dc_roadmap_get_nodes");
}
std::vector<dc_roadmap_edge> roadmap_edges(const Context& ctx) {
  return fetch<dc_roadmap_edge>(ctx, dc_roadmap_get_edges, "dc_roadmap_get_edges");
}

}  // namespace host
