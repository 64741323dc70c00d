// dronecine-host run SCENARIO.json -o OUTDIR: the main job. Loads the scenario's scene and
// obstacles, prints a summary, renders the scenario's shots and writes report.json.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "render.hpp"
#include "scenario.hpp"

namespace host {
namespace {

int run(const std::string& scenario_path, const std::string& out_dir) {
  const auto t0 = std::chrono::steady_clock::now();
  const Scenario sc = load_scenario(scenario_path);
  std::filesystem::create_directories(out_dir);
  Context ctx;
  load_scenario_scene(ctx, sc);
  dc_scene_info info{};
  info.size = sizeof info;
  ctx.check(dc_scene_get_info(ctx.get(), &info), "dc_scene_get_info");

  int obstacles = 0;
  for (const auto& o : sc.doc.value("obstacles", nlohmann::json::array())) {
    dc_obstacle_desc d = dc_default_obstacle_desc();
    const std::string kind = o.value("kind", std::string("sphere"));
    d.kind = kind == "box" ? DC_SHAPE_BOX : kind == "capsule" ? DC_SHAPE_CAPSULE : DC_SHAPE_SPHERE;
    if (kind != "box" && kind != "capsule" && kind != "sphere")
      throw HostError("obstacle kind must be sphere, box or capsule, got '" + kind + "'");
    d.centre = json_vec3(o.at("centre"), "obstacles[].centre");
    d.radius = o.value("radius", d.radius);
    d.half_height = o.value("half_height", d.half_height);
    if (o.contains("half_extents")) d.half_extents = json_vec3(o["half_extents"], "obstacles[].half_extents");
    d.yaw = o.value("yaw_deg", 0.0) * M_PI / 180;
    dc_obstacle_id id;
    ctx.check(dc_obstacle_add(ctx.get(), &d, &id), "adding obstacle " + std::to_string(obstacles));
    ++obstacles;
  }
  double free_vol = 0;
  ctx.check(dc_scene_free_volume(ctx.get(), 4096, &free_vol), "dc_scene_free_volume");

  std::printf("dronecine %s: scenario %s\n", dc_version_string(), sc.doc.value("name", scenario_path).c_str());
  std::printf("  scene      %d triangles, bounds [%.1f..%.1f] x [%.1f..%.1f] x [%.1f..%.1f] m, free %.0f m^3\n",
              info.triangle_count, info.bounds_min.x, info.bounds_max.x, info.bounds_min.y, info.bounds_max.y,
              info.floor_z, info.ceiling_z, free_vol);
  std::printf("  obstacles  %d dynamic\n", obstacles);

  nlohmann::json report;
  report["scenario"] = sc.doc.value("name", scenario_path);
  report["scene"] = {{"triangles", info.triangle_count},
                     {"bounds_min", {info.bounds_min.x, info.bounds_min.y, info.bounds_min.z}},
                     {"bounds_max", {info.bounds_max.x, info.bounds_max.y, info.bounds_max.z}},
                     {"free_volume_m3", free_vol},
                     {"hash", info.content_hash}};
  nlohmann::json shots = nlohmann::json::array();
  for (const auto& s : sc.doc.value("shots", nlohmann::json::array())) {
    ShotCamera cam;
    cam.fov_deg = s.value("fov_deg", 90.0);
    cam.width = s.value("width", 960);
    cam.height = s.value("height", 540);
    look_at(cam, json_vec3(s.at("from"), "shots[].from"), json_vec3(s.at("look_at"), "shots[].look_at"));
    const std::string name = s.value("name", "shot" + std::to_string(shots.size()));
    const std::string file = (std::filesystem::path(out_dir) / (name + ".png")).string();
    const auto r0 = std::chrono::steady_clock::now();
    render(ctx, cam).save_png(file);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - r0).count();
    std::printf("  shot       %s (%.0f ms)\n", file.c_str(), ms);
    shots.push_back({{"name", name}, {"file", file}, {"render_ms", ms}});
  }
  report["shots"] = shots;
  report["total_ms"] = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  const std::string report_file = (std::filesystem::path(out_dir) / "report.json").string();
  std::ofstream(report_file) << report.dump(2) << "\n";
  std::printf("  report     %s\n", report_file.c_str());
  return 0;
}

const Register reg{{"run", "Run a scenario: load, simulate, render shots, write report.json",
                    [](CLI::App& app) {
                      auto path = std::make_shared<std::string>();
                      auto out = std::make_shared<std::string>("out");
                      app.add_option("scenario", *path, "scenario JSON file")->required();
                      app.add_option("-o,--output", *out, "output folder");
                      return [path, out] { return run(*path, *out); };
                    }}};

}  // namespace
}  // namespace host
