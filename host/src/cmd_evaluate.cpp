// dronecine-host evaluate [SCENE] [--actors X,Y,Z;X,Y,Z] [--start-dts ALPHA_DEG,PHI,THETA]
//                         [--goal-dts ALPHA_DEG,PHI,THETA] [--screen X,Y;X,Y] -o OUTDIR
// The paper's qualitative evaluation (section 8): tau-space against Euclidean framing paths,
// compared by the three framing distances along the path and by the actors' visibility.
// Writes evaluate.csv, summary.csv, distance_{position,size,view_angle}.svg, visibility.svg,
// top_view.svg, shot_*.png and shots.png, and prints the summary table (evaluate.hpp).
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>

#include "evaluate.hpp"

namespace host {
namespace {


dc_dts_coord parse_dts(const std::string& text, const std::string& option) {
  const dc_vec3 v = parse_vec3(text, option);
  if (v.x < 0 || v.x >= 180) throw HostError(option + ": ALPHA_DEG must be in [0, 180) (0: from --screen), got " + text);
  if (std::abs(v.y) > 1 || std::abs(v.z) > 1) throw HostError(option + ": PHI and THETA must be in [-1, 1], got " + text);
  return {v.x, v.y, v.z};
}

struct Opts {
  EvaluateOptions e;
  std::string actors = "6,6,1.7;8,6,1.7", start = "40,0.1,0.08", goal = "0,0.2,0.75", screen = "-0.33,0.1;0.33,0.1";
  std::string out = "out/evaluate";
  int seeds = 1;
};

// The same experiment on other roadmaps (seeds seed+1 ...; no cache, so the shared cache file
// is never overwritten): one line per seed and seeds.csv, to see how much a result owes to
// one roadmap.
void repeat_over_seeds(const Opts& o, const EvalResult& first) {
  std::ofstream csv(o.out + "/seeds.csv");
  if (!csv) throw HostError("cannot write '" + o.out + "/seeds.csv'");
  csv << "seed,metric,plan_status,length_m,linear_position_mean,linear_size_mean,linear_view_mean,"
         "goal_position_mean,goal_size_mean,goal_view_mean,both_visible_fraction,min_clearance_m\n";
  std::printf("\nover %d roadmap seeds (distance to the linear interpolation, means; tau | Euclidean):\n", o.seeds);
  std::printf("%6s %15s %15s %15s %15s %17s\n", "seed", "length (m)", "position", "size", "view angle", "both visible");
  int tau_view_wins = 0, tau_size_wins = 0, tau_position_wins = 0, ties = 0, compared = 0;
  for (int k = 0; k < o.seeds; ++k) {
    EvaluateOptions e = o.e;
    e.roadmap.seed = o.e.roadmap.seed + static_cast<uint64_t>(k);
    e.roadmap.quiet = true;
    if (k > 0) e.roadmap.cache = "none";
    EvalResult other;
    if (k > 0) {
      Context ctx;
      other = run_evaluation(ctx, e);
    }
    const EvalResult& r = k == 0 ? first : other;
    for (const EvalPath& p : r.paths) {
      const EvalSummary& s = p.summary;
      csv << e.roadmap.seed << ',' << (p.metric == DC_METRIC_TAU ? "tau" : "euclidean") << ','
          << dc_plan_status_name(p.plan_status) << ',' << p.length << ',' << s.mean_linear[0] << ',' << s.mean_linear[1]
          << ',' << s.mean_linear[2] << ',' << s.mean_goal[0] << ',' << s.mean_goal[1] << ',' << s.mean_goal[2] << ','
          << s.both_visible << ',' << s.min_clearance << '\n';
    }
    const EvalSummary &t = r.paths[0].summary, &u = r.paths[1].summary;
    if (!r.paths[0].found() || !r.paths[1].found()) {
      std::printf("%6llu   no path (%s | %s)\n", static_cast<unsigned long long>(e.roadmap.seed),
                  dc_plan_status_name(r.paths[0].plan_status), dc_plan_status_name(r.paths[1].plan_status));
      continue;
    }
    std::printf("%6llu %7.2f|%-7.2f %7.3f|%-7.3f %7.3f|%-7.3f %7.3f|%-7.3f %7.1f%%|%5.1f%%\n",
                static_cast<unsigned long long>(e.roadmap.seed), r.paths[0].length, r.paths[1].length, t.mean_linear[0],
                u.mean_linear[0], t.mean_linear[1], u.mean_linear[1], t.mean_linear[2], u.mean_linear[2],
                100 * t.both_visible, 100 * u.both_visible);
    ++compared;
    if (std::abs(t.mean_linear[2] - u.mean_linear[2]) < 1e-9) {
      ++ties;  // both planners picked the same portals
      continue;
    }
    tau_view_wins += t.mean_linear[2] < u.mean_linear[2];
    tau_size_wins += t.mean_linear[1] < u.mean_linear[1];
    tau_position_wins += t.mean_linear[0] < u.mean_linear[0];
  }
  std::printf("tau-space closer to linear on %d of %d differing seeds for the view angle, %d for size, %d for screen "
              "position (%d seeds gave both planners the same path)\n",
              tau_view_wins, compared - ties, tau_size_wins, tau_position_wins, ties);
}

int run(Opts& o) {
  const auto actors = parse_pair<dc_vec3>(o.actors, "--actors", parse_vec3);
  o.e.actors[0] = actors[0];
  o.e.actors[1] = actors[1];
  const auto screen = parse_pair<dc_vec2>(o.screen, "--screen", parse_vec2);
  o.e.screen[0] = screen[0];
  o.e.screen[1] = screen[1];
  o.e.start_dts = parse_dts(o.start, "--start-dts");
  o.e.goal_dts = parse_dts(o.goal, "--goal-dts");
  Context ctx;
  const EvalResult r = run_evaluation(ctx, o.e);
  print_evaluation(o.e, r);
  const auto files = write_evaluation(ctx, o.e, r, o.out);
  std::printf("wrote %zu files to %s (evaluate.csv, summary.csv, distance_*.svg, visibility.svg, top_view.svg, shots.png)\n",
              files.size(), o.out.c_str());
  const bool found = r.paths[0].found() && r.paths[1].found();
  if (o.seeds > 1) repeat_over_seeds(o, r);
  return found ? 0 : 2;
}

const Register reg{{"evaluate",
                    "The paper's evaluation: tau-space vs Euclidean framing paths, framing distances and visibility",
                    [](CLI::App& app) {
                      auto o = std::make_shared<Opts>();
                      o->e.roadmap.scene = "samples/scenes/studio.obj";
                      app.add_option("scene", o->e.roadmap.scene, "scene file (default samples/scenes/studio.obj)");
                      app.add_option("--cache", o->e.roadmap.cache, "roadmap cache file (default: SCENE.dcrm; 'none' disables it)");
                      app.add_option("--floor", o->e.roadmap.floor_z, "floor height in metres (sample scenes: 0)");
                      app.add_option("--seed", o->e.roadmap.seed, "roadmap sampling seed");
                      app.add_option("--drone-radius", o->e.roadmap.drone_radius, "drone radius in metres");
                      app.add_option("--threads", o->e.roadmap.threads, "roadmap worker threads");
                      app.add_flag("--quiet", o->e.roadmap.quiet, "no progress bar");
                      app.add_option("--actors", o->actors, "heads of actors A and B: X,Y,Z;X,Y,Z (m); they face each other");
                      app.add_option("--start-dts", o->start,
                                     "start viewpoint ALPHA_DEG,PHI,THETA in the Drone Toric Space (ALPHA_DEG 0: from --screen)");
                      app.add_option("--goal-dts", o->goal, "goal viewpoint ALPHA_DEG,PHI,THETA (ALPHA_DEG 0: from --screen)");
                      app.add_option("--screen", o->screen, "the goal's screen positions of A and B: X,Y;X,Y in [-1,1]");
                      app.add_option("--safety", o->e.safety_distance, "safety distance d_S (m)");
                      app.add_option("--occlusion-weight", o->e.occlusion_weight, "w_o in [0,1] of both planners");
                      app.add_option("--fov", o->e.fov_deg, "horizontal field of view (degrees)");
                      app.add_option("--tilt-min", o->e.tilt_min_deg, "gimbal tilt minimum (degrees)");
                      app.add_option("--tilt-max", o->e.tilt_max_deg, "gimbal tilt maximum (degrees)");
                      app.add_option("--actor-radius", o->e.target_radius, "radius whose image is an actor's size (m)");
                      app.add_option("--samples", o->e.samples, "samples per path, uniform in arc length");
                      app.add_flag("!--no-actor-obstacles", o->e.actor_obstacles,
                                   "do not add the actors as obstacles (paths may fly through them)");
                      app.add_option("--seeds", o->seeds,
                                     "also repeat on roadmap seeds SEED+1 ... SEED+N-1 and print how often tau-space wins");
                      app.add_option("-o,--output", o->out, "output folder")->required();
                      return [o] { return run(*o); };
                    }}};

}  // namespace
}  // namespace host
