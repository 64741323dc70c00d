// dronecine-host plan SCENE: a framing-mode plan (--start, --goal, --target-a/b, --metric) or
// a sketch-mode plan (--sketch "x,y,z;x,y,z;..."), printed as a polyline and drawn as SVG.
#include <cstdio>
#include <sstream>

#include "plan_explain.hpp"
#include "roadmap_host.hpp"
#include "shot.hpp"
#include "topview.hpp"

namespace host {
namespace {

std::vector<dc_vec3> parse_sketch(const std::string& text) {
  std::vector<dc_vec3> pts;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ';'))
    if (!item.empty()) pts.push_back(parse_vec3(item, "--sketch"));
  if (pts.size() < 2) throw HostError("--sketch needs at least two 'x,y,z' points separated by ';'");
  return pts;
}

void print_result(const Context& ctx, const dc_plan_result& r, const dc_vec3& start, const dc_vec3& goal, double radius) {
  const dc_vec3& where = r.status == DC_PLAN_INVALID_GOAL ? goal : start;
  std::printf("status      %s\n", explain_plan_status(ctx, r.status, where, radius).c_str());
  std::printf("points      %d, length %.2f m, cost %.4f, expansions %d\n", r.point_count, r.length, r.cost, r.expansions);
  for (int32_t i = 0; i < r.point_count; ++i)
    std::printf("  %3d  %8.3f %8.3f %8.3f  node %6d  portal r %.2f%s\n", i, r.points[i].x, r.points[i].y, r.points[i].z,
                r.nodes[i], r.portals[i].radius,
                r.sketch_index ? ("  sketch " + std::to_string(r.sketch_index[i])).c_str() : "");
}

struct PlanOptions {
  RoadmapOptions roadmap;
  std::string start, goal, target_a = "6,5,1.6", target_b = "8,6,1.6", metric = "tau", sketch, svg = "plan.svg";
  double weight = 0.5;
};

int run(const PlanOptions& o) {
  Context ctx;
  prepare_roadmap(ctx, o.roadmap);
  dc_plan_result r{};
  r.size = sizeof r;
  std::vector<dc_vec3> sketch;
  if (!o.sketch.empty()) {
    sketch = parse_sketch(o.sketch);
    auto req = dc_default_sketch_plan_request();
    ctx.check(dc_plan_sketch(ctx.get(), sketch.data(), static_cast<int32_t>(sketch.size()), &req, &r), "dc_plan_sketch");
  } else {
    if (o.start.empty() || o.goal.empty()) throw HostError("framing mode needs --start and --goal (or give --sketch)");
    if (o.metric != "tau" && o.metric != "euclidean") throw HostError("--metric must be 'tau' or 'euclidean'");
    auto req = dc_default_framing_plan_request();
    req.metric = o.metric == "tau" ? DC_METRIC_TAU : DC_METRIC_EUCLIDEAN;
    req.start = parse_vec3(o.start, "--start");
    req.goal = parse_vec3(o.goal, "--goal");
    req.target_a = parse_vec3(o.target_a, "--target-a");
    req.target_b = parse_vec3(o.target_b, "--target-b");
    req.occlusion_weight = o.weight;
    ctx.check(dc_plan_framing(ctx.get(), &req, &r), "dc_plan_framing");
  }
  dc_vec3 start{}, goal{};
  if (sketch.empty()) start = parse_vec3(o.start, "--start"), goal = parse_vec3(o.goal, "--goal");
  else start = sketch.front(), goal = sketch.back();
  print_result(ctx, r, start, goal, o.roadmap.drone_radius);
  if (!o.svg.empty()) {
    TopView view(ctx, o.svg, std::string(sketch.empty() ? "Framing plan (" + o.metric + ")" : std::string("Sketch plan")) + ": " +
                                 dc_plan_status_name(r.status));
    const std::vector<dc_vec3> path(r.points, r.points + r.point_count);
    const Rgb plan{20, 130, 60}, ask{200, 40, 40};
    if (!sketch.empty()) {
      view.path(sketch, {ask, 2, 1, {6, 4}});
      view.legend(Symbol::Line, {ask, 2, 1, {6, 4}}, "sketch (as drawn)");
    } else {
      for (const auto& [name, p] : {std::pair{"A", parse_vec3(o.target_a, "--target-a")}, std::pair{"B", parse_vec3(o.target_b, "--target-b")}}) {
        view.mark(Symbol::Disc, p, {actor_colour(name[0] == 'A' ? 0 : 1), 1, 1, {}}, 16);
        view.label(p, name, actor_colour(name[0] == 'A' ? 0 : 1));
      }
      view.legend(Symbol::Disc, {{90, 90, 90}, 1, 1, {}}, "target");
    }
    view.path(path, {plan, 3, 1, {}});
    for (const auto& p : path) view.mark(Symbol::Disc, p, {plan, 1, 1, {}}, 7);
    view.legend(Symbol::Line, {plan, 3, 1, {}}, "planned path (portal centres)");
    if (!path.empty()) {
      view.mark(Symbol::Square, path.front(), {{20, 20, 20}, 1, 1, {}}, 14);
      view.mark(Symbol::Diamond, path.back(), {{20, 20, 20}, 2, 1, {}}, 14);
      view.legend(Symbol::Square, {{20, 20, 20}, 1, 1, {}}, "start");
      view.legend(Symbol::Diamond, {{20, 20, 20}, 2, 1, {}}, "goal");
    }
    view.finish();
    std::printf("top view    %s\n", o.svg.c_str());
  }
  return r.status == DC_PLAN_EXACT || r.status == DC_PLAN_APPROXIMATE ? 0 : 2;
}

const Register reg{{"plan", "Plan a framing-mode (tau-space or Euclidean) or sketch-mode path on the roadmap",
                    [](CLI::App& app) {
                      auto o = std::make_shared<PlanOptions>();
                      add_roadmap_options(app, o->roadmap);
                      app.add_option("--start", o->start, "start drone position x,y,z (metres)");
                      app.add_option("--goal", o->goal, "goal drone position x,y,z");
                      app.add_option("--target-a", o->target_a, "first target x,y,z");
                      app.add_option("--target-b", o->target_b, "second target x,y,z");
                      app.add_option("--metric", o->metric, "tau (paper) or euclidean (Oskam)");
                      app.add_option("--occlusion-weight", o->weight, "w_o in [0,1]");
                      app.add_option("--sketch", o->sketch, "sketch polyline 'x,y,z;x,y,z;...' (sketch mode)");
                      app.add_option("--svg", o->svg, "top-view SVG output ('' to skip)");
                      return [o] { return run(*o); };
                    }}};

}  // namespace
}  // namespace host
