// dronecine-host run SCENARIO.json -o OUTDIR [--video] [--frames DIR]: the main job.
// Simulates the scenario through the director (dc_step) and writes report.json and
// report.html, one trajectory CSV per drone, a top view, framing-error plots, shots from every
// drone's camera and, with several drones, contact sheets of all views side by side; with
// --video an MP4 of every drone's camera (video.hpp).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numeric>

#include "planning.hpp"
#include "roadmap_host.hpp"
#include "held_framing.hpp"
#include "run_loop.hpp"
#include "plot.hpp"
#include "report_html.hpp"
#include "shot.hpp"
#include "topview.hpp"
#include "video.hpp"
#include "safety_report.hpp"

namespace host {
namespace {

namespace fs = std::filesystem;

nlohmann::json json_of(const StreamStat& st) {
  const Stat s = st.stat();
  return {{"mean", s.mean}, {"median", s.median}, {"max", s.max}, {"samples", s.n}};
}

void write_topview(const Context& ctx, ScenarioRun& run, const std::string& file) {
  TopView view(ctx, file, "Top view of the run");
  view.subtitle(run.doc().value("name", std::string()));
  for (size_t k = 0; k < run.targets().size(); ++k) {
    const auto& path = run.targets()[k].path.items();
    const Rgb c = actor_colour(static_cast<int>(k));
    view.path(path, {c, 3, 0.8, {}});
    if (path.empty()) continue;
    view.mark(Symbol::Ring, path.front(), {c, 2, 1, {}}, 12);
    view.mark(Symbol::Disc, path.back(), {c, 2, 1, {}}, 16);
    view.label(path.back(), run.targets()[k].name, c);
  }
  view.legend(Symbol::Line, {{90, 90, 90}, 3, 0.8, {}}, "actor walking (colour per actor)");
  if (run.obstacle_count() > 0) {
    const Stroke moving{{150, 80, 20}, 6, 0.35, {}};
    std::vector<std::vector<dc_vec3>> tracks(static_cast<size_t>(run.obstacle_count()));
    for (double t = 0; t <= run.time() + 1e-9; t += 0.25)
      for (size_t k = 0; k < tracks.size(); ++k) tracks[k].push_back(run.obstacles_at(t)[k].centre);
    for (const auto& tr : tracks) {
      view.path(tr, moving);
      view.mark(Symbol::Disc, tr.back(), {{150, 80, 20}, 1, 1, {}}, 12);
    }
    view.legend(Symbol::Line, moving, "dynamic obstacle's track (dot: at the end)");
  }
  view.legend(Symbol::Ring, {{90, 90, 90}, 2, 1, {}}, "actor start");
  view.legend(Symbol::Disc, {{90, 90, 90}, 2, 1, {}}, "actor at the end");
  for (size_t k = 0; k < run.drones().size(); ++k) {
    const auto& d = run.drones()[k];
    const Rgb c = drone_colour(static_cast<int>(k)), pale = lighter(c, 0.55);
    for (const auto& p : d.paths) view.path(p, {pale, 1.2, 1, {4, 3}});
    for (const auto& cv : d.curves) view.path(cv, {pale, 2, 1, {}});
    std::vector<dc_vec3> flown = d.samples.flown.items();
    if (!d.samples.empty()) flown.push_back(d.samples.back().state.position);
    view.path(flown, {c, 2.5, 1, {}});
    if (flown.empty()) continue;
    view.mark(Symbol::Square, flown.front(), {c, 1, 1, {}}, 14);
    for (const auto& vp : d.samples.viewpoints.items()) view.mark(Symbol::Diamond, vp, {c, 2, 1, {}}, 13);
    view.mark(Symbol::Triangle, flown.back(), {c, 1, 1, {}}, 14);
    view.label(flown.front(), d.name, c);
    view.legend(Symbol::Line, {c, 2.5, 1, {}}, d.name + ": flown");
    view.legend(Symbol::Line, {pale, 2, 1, {}}, d.name + ": smoothed plans (replans)");
    view.legend(Symbol::Line, {pale, 1.2, 1, {4, 3}}, d.name + ": roadmap paths");
  }
  view.legend(Symbol::Square, {{60, 60, 60}, 1, 1, {}}, "drone start");
  view.legend(Symbol::Diamond, {{60, 60, 60}, 2, 1, {}}, "requested viewpoint (goal)");
  view.legend(Symbol::Triangle, {{60, 60, 60}, 1, 1, {}}, "drone at the end");
  view.finish();
}

void write_plots(std::vector<RunDrone>& drones, const std::string& dir) {
  for (size_t k = 0; k < drones.size(); ++k) {
    const auto& d = drones[k];
    Series pos{"screen position", {210, 60, 60}, {}, {}}, size{"size", {50, 90, 200}, {}, {}},
        view{"view angle", {40, 150, 70}, {}, {}};
    for (const auto& s : d.samples.plot.items()) {
      pos.x.push_back(s.t); pos.y.push_back(s.position);
      size.x.push_back(s.t); size.y.push_back(s.size);
      view.x.push_back(s.t); view.y.push_back(s.view_angle);
    }
    if (pos.x.empty()) continue;
    write_line_plot((fs::path(dir) / (d.name + "_framing_error.svg")).string(),
                    {"Framing error of " + d.name + " against its request", "time (s)",
                     "distance (0: as requested, 2: opposite)"},
                    {pos, size, view});
  }
}

std::vector<ShotActor> actors_at(ScenarioRun& run, double t, std::vector<dc_target_id>* ids) {
  std::vector<ShotActor> out;
  for (size_t k = 0; k < run.targets().size(); ++k) {
    const auto& tg = run.targets()[k];
    const auto p = tg.track.position(t);
    out.push_back({tg.name, {p.x(), p.y(), p.z()}, actor_colour(static_cast<int>(k))});
    if (ids) ids->push_back(tg.id);
  }
  return out;
}

nlohmann::json take_shots(const Context& ctx, ScenarioRun& run, const ShotRequest& shot, const std::string& dir, int w, int h) {
  nlohmann::json files = nlohmann::json::array();
  std::vector<Image> views;
  auto& drones = run.drones();
  const auto framings = framing_names(ctx);
  std::vector<dc_target_id> ids;
  const auto actors = actors_at(run, run.time(), &ids);
  for (size_t i = 0; i < drones.size(); ++i) {
    const ShotCamera cam = run.camera_of(static_cast<int>(i), w, h);
    Image img = render(ctx, cam, run.props_for(static_cast<int>(i)));
    ShotOverlay o = overlay_of(drones[i].name, drones[i].samples.back().out, framings, actors, ids);
    o.time = timecode(run.time(), 1 / run.dt());
    draw_overlay(img, cam, o);
    const std::string file = (fs::path(dir) / (shot.name + "_" + drones[i].name + ".png")).string();
    img.save_png(file);
    files.push_back(file);
    views.push_back(std::move(img));
  }
  if (views.size() > 1) {
    const std::string file = (fs::path(dir) / (shot.name + "_contact_sheet.png")).string();
    contact_sheet(views).save_png(file);
    files.push_back(file);
  }
  return files;
}

int run(const std::string& scenario_path, const std::string& out_dir, bool quiet, VideoOptions video,
        const PlanningOption& planning, double settle, double anticipation) {
  const HeldFramingTally settle_check(settle);  // a bad --settle fails before the simulation
  const auto t0 = std::chrono::steady_clock::now();
  check_video_tools(video);  // before the simulation, not after it
  const Scenario sc = load_scenario(scenario_path);
  fs::create_directories(out_dir);
  Context ctx;
  apply_planning(ctx, planning);
  ScenarioRun run(ctx, sc, quiet);
  apply_anticipation(ctx, anticipation);  // over the scenario's, before the first step
  for (auto& d : run.drones()) d.held = HeldFramingTally(settle);
  run.set_lockstep(planning.mode == "lockstep");
  // Streamed as the run goes: an hour-long run never holds its samples.
  for (auto& d : run.drones()) d.samples.stream_csv((fs::path(out_dir) / (d.name + "_trajectory.csv")).string());
  // The video renders every tick after the run, so only then is the whole history kept.
  if (video.wanted())
    for (auto& d : run.drones()) d.samples.keep_history();
  const int w = sc.doc.value("shot_width", 640), h = sc.doc.value("shot_height", 360);
  std::printf("dronecine %s: scenario '%s'\n", dc_version_string(), sc.doc.value("name", scenario_path).c_str());
  std::printf("  roadmap    %s (%.0f ms)\n", run.roadmap_summary().c_str(), run.roadmap_ms());
  nlohmann::json shots = nlohmann::json::array();
  size_t next_shot = 0;
  auto shot_list = run.shots();
  std::sort(shot_list.begin(), shot_list.end(), [](const auto& a, const auto& b) { return a.t < b.t; });
  const auto sim0 = std::chrono::steady_clock::now();
  int ticks = 0;
  while (!run.finished()) {
    run.tick();
    ++ticks;
    while (next_shot < shot_list.size() && shot_list[next_shot].t <= run.time() + 1e-9) {
      shots.push_back({{"t", run.time()}, {"name", shot_list[next_shot].name},
                       {"files", take_shots(ctx, run, shot_list[next_shot], out_dir, w, h)}});
      ++next_shot;
    }
  }
  const double sim_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - sim0).count();

  nlohmann::json report;
  report["scenario"] = sc.doc.value("name", scenario_path);
  report["duration_s"] = run.time();
  report["ticks"] = ticks;
  report["roadmap"] = {{"summary", run.roadmap_summary()}, {"ms", run.roadmap_ms()}};
  report["simulation_ms"] = sim_ms;
  char hash[32];
  std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(run.trajectory_hash()));
  report["trajectory_hash"] = hash;
  dc_coordination_stats cs{};
  cs.size = sizeof cs;
  ctx.check(dc_coordination_get_stats(ctx.get(), &cs), "dc_coordination_get_stats");
  report["coordination"] = {{"assignments", cs.assignments}, {"repairs", cs.repairs}, {"hard_conflicts_now", cs.hard_conflicts},
                            {"soft_conflicts_now", cs.soft_conflicts}};
  nlohmann::json drones = nlohmann::json::array();
  dc_safety_settings safety = dc_default_safety_settings();
  ctx.check(dc_safety_get(ctx.get(), &safety), "dc_safety_get");
  int contact = 0;
  for (auto& d : run.drones()) {
    const SampleLog& log = d.samples;
    const SafetyTally& st = tally_safety(d);
    contact += st.contact_ticks();
    const std::string csv = (fs::path(out_dir) / (d.name + "_trajectory.csv")).string();
    const Stat trk = log.track.stat();
    const double min_clear = log.min_clearance;
    const HeldFraming held = d.held.result();
    drones.push_back({{"name", d.name},
                      {"csv", csv},
                      {"plans", log.plans},
                      {"planning_ms", json_of(log.plan_ms)},
                      {"smoothing_ms", json_of(log.smooth_ms)},
                      {"tracking_error_m", json_of(log.track)},
                      {"min_clearance_m", std::isfinite(min_clear) ? min_clear : -1.0},
                      {"framing_error", {{"position", json_of(log.err_position)}, {"size", json_of(log.err_size)}, {"view_angle", json_of(log.err_view)}}},
                      {"held_framing", json_of(held, settle)},
                      {"viewpoint_faster_than_drone_s", d.outpaced_s},
                      {"framed_fraction_all_targets_visible", log.framed ? static_cast<double>(log.visible_all) / log.framed : 0.0},
                      {"steps_with_hard_conflicts", log.hard},
                      {"final_mode", mode_name(d.samples.empty() ? 0 : d.samples.back().out.mode)},
                      {"safety", safety_json(st)}});
    std::printf("  drone      %-8s %3d plans, tracking %.3f m mean / %.3f m max, min clearance %.2f m, framing err %.3f/%.3f/%.3f\n",
                d.name.c_str(), log.plans, trk.mean, trk.max, min_clear, log.err_position.stat().mean, log.err_size.stat().mean,
                log.err_view.stat().mean);
    std::printf("  held       %-8s %4d ticks (settled %.0f s): position %.0f%% within 0.1 (%.0f%% within 0.05), mean %.3f; "
                "size mean %.3f; view angle mean %.3f; %d ticks moved by safety (%.0f%% within 0.1)\n",
                d.name.c_str(), held.ticks, settle, 100 * held.position.within_01, 100 * held.position.within_005,
                held.position.mean, held.size.mean, held.view_angle.mean, held.safety_ticks, 100 * held.safety_position.within_01);
    std::printf("  safety     %-8s %s\n", d.name.c_str(), safety_line(st).c_str());
  }
  report["safety"] = {{"margin_m", safety.margin}, {"horizon_s", safety.horizon}, {"contact_ticks", contact},
                      {"contact", contact > 0}};
  report["drones"] = drones;
  report["shots"] = shots;
  write_topview(ctx, run, (fs::path(out_dir) / "topview.svg").string());
  write_plots(run.drones(), out_dir);
  if (video.wanted()) {
    video.quiet = video.quiet || quiet;
    report["video"] = write_video(ctx, run, video, out_dir);
  }
  report["total_ms"] = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  const std::string report_file = (fs::path(out_dir) / "report.json").string();
  std::ofstream(report_file) << report.dump(2) << "\n";
  write_report_html(report, out_dir);
  std::printf("  simulated  %.1f s in %d ticks (%.0f ms), %zu shot times, coordination: %d assignments, %d repairs\n",
              run.time(), ticks, sim_ms, shots.size(), cs.assignments, cs.repairs);
  std::printf("  wrote      %s, report.html, topview.svg, *_trajectory.csv, *_framing_error.svg, shots%s\n",
              report_file.c_str(), report.contains("video") ? ", videos" : "");
  if (contact > 0) {
    std::printf("  CONTACT    a drone was inside its radius for %d ticks: exit status %d\n", contact, kExitContact);
    return kExitContact;
  }
  return 0;
}

const Register reg{{"run", "Run a scenario through the director and the simulator; write report, CSV, plots, shots",
                    [](CLI::App& app) {
                      auto path = std::make_shared<std::string>();
                      auto out = std::make_shared<std::string>("out");
                      auto quiet = std::make_shared<bool>(false);
                      auto video = std::make_shared<VideoOptions>();
                      app.add_option("scenario", *path, "scenario JSON file")->required();
                      app.add_option("-o,--output", *out, "output folder");
                      auto settle = std::make_shared<double>(kDefaultSettleTime);
                      app.add_flag("--quiet", *quiet, "no progress output");
                      add_video_options(app, *video);
                      auto planning = std::make_shared<PlanningOption>();
                      add_planning_options(app, *planning, "sync");
                      app.add_option("--settle", *settle, "held-framing statistics: seconds a request must be active (default 3)");
                      auto anticipation = std::make_shared<double>(-1);
                      add_anticipation_option(app, *anticipation);
                      return [path, out, quiet, video, planning, settle, anticipation] {
                        return run(*path, *out, *quiet, *video, *planning, *settle, *anticipation);
                      };
                    }}};

}  // namespace
}  // namespace host
