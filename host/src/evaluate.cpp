// The paper's qualitative evaluation (section 8), host side: see evaluate.hpp.
#include "evaluate.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "image.hpp"
#include "plot.hpp"
#include "render.hpp"
#include "shot.hpp"
#include "topview.hpp"
#include "video.hpp"

namespace host {
namespace {

namespace fs = std::filesystem;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

double dist(const dc_vec3& a, const dc_vec3& b) { return std::hypot(a.x - b.x, a.y - b.y, a.z - b.z); }

double lerp(double a, double b, double s) { return a + (b - a) * s; }

dc_camera camera_of(const EvaluateOptions& o) {
  dc_camera cam = dc_default_camera();
  cam.fov_h = o.fov_deg * kDeg;
  cam.aspect = o.aspect;
  return cam;
}

dc_orientation_settings orientation_of(const EvaluateOptions& o) {
  dc_orientation_settings s = dc_default_orientation_settings();
  s.tilt_min = o.tilt_min_deg * kDeg;
  s.tilt_max = o.tilt_max_deg * kDeg;
  return s;
}

struct Setup {
  dc_camera cam;
  dc_orientation_settings orient;
  dc_framed_target targets[2];
  dc_vec3 heads[2];
  dc_vec2 screen[2];
  double d_s;
};

// Algorithm 1 at p for the goal's screen positions, then the pose.
dc_drone_pose orient(const Context& ctx, const Setup& su, const dc_vec3& p, double* error) {
  dc_orientation_result res{};
  ctx.check(dc_orientation_solve(ctx.get(), p, su.heads, su.screen, 2, &su.cam, &su.orient, &res, nullptr),
            "dc_orientation_solve");
  if (error) *error = res.mean_screen_error;
  return {p, res.roll, res.pitch, res.yaw, res.tilt};
}

// The framing seen from p (camera oriented by Algorithm 1) as a request: measured screen
// positions, sizes and view angles.
MeasuredFraming measure(const Context& ctx, const Setup& su, const dc_vec3& p) {
  MeasuredFraming m;
  m.position = p;
  const dc_drone_pose pose = orient(ctx, su, p, &m.orientation_error);
  m.yaw = pose.yaw;
  m.tilt = pose.tilt;
  ctx.check(dc_dts_from_world(ctx.get(), su.heads[0], su.heads[1], su.d_s, p, &m.dts, nullptr), "dc_dts_from_world");
  dc_framing_spec any[2] = {{{0, 0}, 0.1, 0, 0}, {{0, 0}, 0.1, 0, 0}};
  dc_framing_metrics fm{};
  dc_framing_target_metrics per[2]{};
  ctx.check(dc_framing_evaluate(ctx.get(), &su.cam, &pose, su.targets, any, 2, &fm, per), "dc_framing_evaluate");
  for (int i = 0; i < 2; ++i) m.spec[i] = {per[i].screen, per[i].screen_size, per[i].view_azimuth, per[i].view_elevation};
  return m;
}

// The framing a linear interpolation of the start and goal framings asks for at s: screen
// positions and sizes interpolated, view azimuths along the shorter way, elevations linearly.
dc_framing_spec interpolate(const dc_framing_spec& a, const dc_framing_spec& b, double s) {
  dc_framing_spec out;
  out.screen = {lerp(a.screen.x, b.screen.x, s), lerp(a.screen.y, b.screen.y, s)};
  out.screen_size = lerp(a.screen_size, b.screen_size, s);
  out.view_azimuth = a.view_azimuth + s * std::remainder(b.view_azimuth - a.view_azimuth, 2 * kPi);
  out.view_elevation = lerp(a.view_elevation, b.view_elevation, s);
  return out;
}

// Times at n arc lengths evenly spaced from 0 to the curve's length, from a dense time sampling.
std::vector<std::pair<double, double>> uniform_in_length(const Context& ctx, dc_trajectory_id id, int n, double* length) {
  const int dense = std::max(4000, 40 * n);
  std::vector<dc_trajectory_sample> ts(dense);
  ctx.check(dc_trajectory_sample_uniform(ctx.get(), id, dense, ts.data()), "dc_trajectory_sample_uniform");
  std::vector<double> cum(dense, 0.0);
  for (int i = 1; i < dense; ++i) cum[i] = cum[i - 1] + dist(ts[i - 1].position, ts[i].position);
  *length = cum.back();
  std::vector<std::pair<double, double>> out;  // (arc, t)
  int j = 1;
  for (int k = 0; k < n; ++k) {
    const double target = cum.back() * k / (n - 1);
    while (j < dense - 1 && cum[j] < target) ++j;
    const double seg = cum[j] - cum[j - 1];
    const double f = seg > 0 ? std::clamp((target - cum[j - 1]) / seg, 0.0, 1.0) : 1.0;
    out.push_back({target, k == n - 1 ? ts.back().t : lerp(ts[j - 1].t, ts[j].t, f)});
  }
  return out;
}

void summarise(EvalPath& p) {
  EvalSummary& s = p.summary;
  s = {};
  if (p.samples.empty()) return;
  s.min_clearance = s.min_actor_distance = 1e300;
  for (const EvalSample& e : p.samples) {
    const double g[3] = {e.to_goal.position, e.to_goal.screen_size, e.to_goal.view_angle};
    const double l[3] = {e.to_linear.position, e.to_linear.screen_size, e.to_linear.view_angle};
    for (int k = 0; k < 3; ++k) {
      s.mean_goal[k] += g[k];
      s.max_goal[k] = std::max(s.max_goal[k], g[k]);
      s.mean_linear[k] += l[k];
      s.max_linear[k] = std::max(s.max_linear[k], l[k]);
    }
    s.both_visible += e.both_visible;
    s.min_clearance = std::min(s.min_clearance, e.clearance);
    s.min_actor_distance = std::min(s.min_actor_distance, e.actor_distance);
  }
  const double n = static_cast<double>(p.samples.size());
  for (int k = 0; k < 3; ++k) s.mean_goal[k] /= n, s.mean_linear[k] /= n;
  s.both_visible /= n;
}

void run_path(const Context& ctx, const EvaluateOptions& o, const Setup& su, const EvalResult& r, EvalPath& path) {
  dc_framing_plan_request req = dc_default_framing_plan_request();
  req.metric = path.metric;
  req.start = r.start.position;
  req.goal = r.goal.position;
  req.target_count = 2;
  req.target_a = su.heads[0];
  req.target_b = su.heads[1];
  req.safety_distance = o.safety_distance;
  req.occlusion_weight = o.occlusion_weight;
  dc_plan_result plan{};
  plan.size = sizeof plan;
  ctx.check(dc_plan_framing(ctx.get(), &req, &plan), "dc_plan_framing (" + path.name + ")");
  path.plan_status = plan.status;
  path.plan_cost = plan.cost;
  path.plan_length = plan.length;
  path.plan_expansions = plan.expansions;
  if (plan.status != DC_PLAN_EXACT && plan.status != DC_PLAN_APPROXIMATE) return;
  path.plan_points.assign(plan.points, plan.points + plan.point_count);
  path.plan_portals.assign(plan.portals, plan.portals + plan.point_count);

  dc_trajectory_settings ts = dc_default_trajectory_settings();
  dc_trajectory_id id{};
  ctx.check(dc_trajectory_smooth(ctx.get(), path.plan_points.data(), path.plan_portals.data(), plan.point_count, &ts, &id),
            "dc_trajectory_smooth (" + path.name + ")");
  dc_trajectory_info info{};
  info.size = sizeof info;
  ctx.check(dc_trajectory_get_info(ctx.get(), id, &info), "dc_trajectory_get_info");
  path.smooth_status = info.status;
  path.duration = info.duration;
  const auto at = uniform_in_length(ctx, id, o.samples, &path.length);

  for (const auto& [arc, t] : at) {
    dc_trajectory_sample ts_at{};
    ctx.check(dc_trajectory_evaluate(ctx.get(), id, t, &ts_at), "dc_trajectory_evaluate");
    EvalSample e;
    e.arc = arc;
    e.s = path.length > 0 ? arc / path.length : 1.0;
    e.t = t;
    e.position = ts_at.position;
    const dc_drone_pose pose = orient(ctx, su, e.position, &e.orientation_error);
    e.yaw = pose.yaw;
    e.tilt = pose.tilt;
    ctx.check(dc_dts_from_world(ctx.get(), su.heads[0], su.heads[1], su.d_s, e.position, &e.dts, nullptr),
              "dc_dts_from_world");
    ctx.check(dc_framing_evaluate(ctx.get(), &su.cam, &pose, su.targets, r.goal.spec, 2, &e.to_goal, e.actor),
              "dc_framing_evaluate (goal)");
    const dc_framing_spec lin[2] = {interpolate(r.start.spec[0], r.goal.spec[0], e.s),
                                    interpolate(r.start.spec[1], r.goal.spec[1], e.s)};
    ctx.check(dc_framing_evaluate(ctx.get(), &su.cam, &pose, su.targets, lin, 2, &e.to_linear, nullptr),
              "dc_framing_evaluate (interpolation)");
    for (int i = 0; i < 2; ++i) e.visible[i] = e.actor[i].on_screen == 1 && e.actor[i].unoccluded == 1;
    e.both_visible = e.visible[0] && e.visible[1];
    ctx.check(dc_scene_clearance(ctx.get(), e.position, &e.clearance, nullptr), "dc_scene_clearance");
    e.actor_distance = std::min(dist(e.position, su.heads[0]), dist(e.position, su.heads[1]));
    path.samples.push_back(e);
  }
  ctx.check(dc_trajectory_destroy(ctx.get(), id), "dc_trajectory_destroy");
  summarise(path);
}

// An actor as the planner and the occlusion test see it: a body capsule and a head sphere,
// each a little inside the host's Prop so renders show the prop, not the obstacle.
void add_actor_obstacles(const Context& ctx, const dc_vec3& head, double floor_z) {
  dc_obstacle_desc body = dc_default_obstacle_desc();
  body.kind = DC_SHAPE_CAPSULE;
  body.radius = 0.19;
  const double z0 = floor_z + 0.2, z1 = head.z - 0.35;
  if (z1 > z0) {
    body.centre = {head.x, head.y, 0.5 * (z0 + z1)};
    body.half_height = 0.5 * (z1 - z0);
    dc_obstacle_id id;
    ctx.check(dc_obstacle_add(ctx.get(), &body, &id), "adding an actor's body");
  }
  dc_obstacle_desc h = dc_default_obstacle_desc();
  h.kind = DC_SHAPE_SPHERE;
  h.centre = head;
  h.radius = 0.12;
  dc_obstacle_id id;
  ctx.check(dc_obstacle_add(ctx.get(), &h, &id), "adding an actor's head");
}

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

}  // namespace

EvalResult run_evaluation(const Context& ctx, const EvaluateOptions& o) {
  if (o.samples < 2) throw HostError("--samples must be >= 2, got " + std::to_string(o.samples));
  if (!(o.target_radius > 0)) throw HostError("--actor-radius must be > 0");
  EvalResult r;
  r.actors[0] = o.actors[0];
  r.actors[1] = o.actors[1];
  if (dist(o.actors[0], o.actors[1]) < 1e-3) throw HostError("--actors: A and B coincide");
  for (int i = 0; i < 2; ++i) {
    const dc_vec3 &me = o.actors[i], &other = o.actors[1 - i];
    r.actor_yaw[i] = std::atan2(-(other.x - me.x), other.y - me.y);  // facing the other actor
  }
  const auto t0 = std::chrono::steady_clock::now();
  prepare_roadmap(ctx, o.roadmap);
  r.roadmap_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();

  Setup su;
  su.cam = camera_of(o);
  su.orient = orientation_of(o);
  su.d_s = o.safety_distance;
  for (int i = 0; i < 2; ++i) {
    su.heads[i] = o.actors[i];
    su.screen[i] = o.screen[i];
    su.targets[i] = {o.actors[i], o.target_radius, r.actor_yaw[i]};
  }
  double screen_alpha = 0;
  ctx.check(dc_dts_alpha_from_screen(ctx.get(), o.screen[0], o.screen[1], &su.cam, &screen_alpha), "alpha of --screen");
  r.start_alpha = o.start_dts.alpha > 0 ? o.start_dts.alpha * kDeg : screen_alpha;
  r.goal_alpha = o.goal_dts.alpha > 0 ? o.goal_dts.alpha * kDeg : screen_alpha;
  if ((o.goal_dts.theta > 0) != (o.screen[0].x < o.screen[1].x))
    std::fprintf(stderr,
                 "warning: goal theta %.3f puts A on the %s of B but --screen wants it on the %s: the goal framing "
                 "cannot be met exactly\n",
                 o.goal_dts.theta, o.goal_dts.theta > 0 ? "left" : "right", o.screen[0].x < o.screen[1].x ? "left" : "right");

  dc_vec3 start_p, goal_p;
  ctx.check(dc_dts_to_world(ctx.get(), su.heads[0], su.heads[1], su.d_s, {r.start_alpha, o.start_dts.phi, o.start_dts.theta},
                            &start_p),
            "--start-dts");
  ctx.check(dc_dts_to_world(ctx.get(), su.heads[0], su.heads[1], su.d_s, {r.goal_alpha, o.goal_dts.phi, o.goal_dts.theta},
                            &goal_p),
            "--goal-dts");
  // The desired framing is the goal's as measured from the goal pose (Algorithm 1 for --screen):
  // screen positions, sizes and view angles, so every distance is 0 at the goal. Algorithm 1
  // keeps roll at 0, so the measured positions can differ from --screen (orientation_error).
  // The start framing is what the same camera sees at the start.
  r.start = measure(ctx, su, start_p);
  r.goal = measure(ctx, su, goal_p);

  if (o.actor_obstacles)
    for (const dc_vec3& a : o.actors) add_actor_obstacles(ctx, a, o.roadmap.floor_z);

  r.paths[0].metric = DC_METRIC_TAU;
  r.paths[0].name = "tau-space";
  r.paths[1].metric = DC_METRIC_EUCLIDEAN;
  r.paths[1].name = "Euclidean";
  for (EvalPath& p : r.paths) run_path(ctx, o, su, r, p);
  return r;
}

std::vector<std::string> write_evaluation(const Context& ctx, const EvaluateOptions& o, const EvalResult& r,
                                          const std::string& dir) {
  fs::create_directories(dir);
  std::vector<std::string> files;
  const auto file = [&](const std::string& name) {
    files.push_back((fs::path(dir) / name).string());
    return files.back();
  };

  {  // One row per sample per metric.
    std::ofstream out(file("evaluate.csv"));
    if (!out) throw HostError("cannot write '" + files.back() + "'");
    out << "metric,sample,s,arc_m,t_s,x,y,z,yaw_rad,tilt_rad,orientation_error,dts_alpha_deg,dts_phi,dts_theta,"
           "goal_position,goal_size,goal_view_angle,linear_position,linear_size,linear_view_angle,"
           "a_screen_x,a_screen_y,a_size,b_screen_x,b_screen_y,b_size,"
           "a_on_screen,a_unoccluded,b_on_screen,b_unoccluded,both_visible,clearance_m,nearest_actor_m\n";
    out.precision(6);
    for (const EvalPath& p : r.paths)
      for (size_t k = 0; k < p.samples.size(); ++k) {
        const EvalSample& e = p.samples[k];
        out << (p.metric == DC_METRIC_TAU ? "tau" : "euclidean") << ',' << k << ',' << e.s << ',' << e.arc << ',' << e.t
            << ',' << e.position.x << ',' << e.position.y << ',' << e.position.z << ',' << e.yaw << ',' << e.tilt << ','
            << e.orientation_error << ',' << e.dts.alpha / kDeg << ',' << e.dts.phi << ',' << e.dts.theta << ','
            << e.to_goal.position << ',' << e.to_goal.screen_size << ',' << e.to_goal.view_angle << ',' << e.to_linear.position
            << ',' << e.to_linear.screen_size << ',' << e.to_linear.view_angle << ',' << e.actor[0].screen.x << ','
            << e.actor[0].screen.y << ',' << e.actor[0].screen_size << ',' << e.actor[1].screen.x << ',' << e.actor[1].screen.y
            << ',' << e.actor[1].screen_size << ',' << e.actor[0].on_screen << ',' << e.actor[0].unoccluded << ','
            << e.actor[1].on_screen << ',' << e.actor[1].unoccluded << ',' << e.both_visible << ',' << e.clearance << ','
            << e.actor_distance << '\n';
      }
  }
  {
    std::ofstream out(file("summary.csv"));
    if (!out) throw HostError("cannot write '" + files.back() + "'");
    out << "metric,plan_status,plan_length_m,length_m,duration_s,goal_position_mean,goal_position_max,goal_size_mean,"
           "goal_size_max,goal_view_mean,goal_view_max,linear_position_mean,linear_position_max,linear_size_mean,"
           "linear_size_max,linear_view_mean,linear_view_max,both_visible_fraction,min_clearance_m,min_actor_distance_m\n";
    out.precision(6);
    for (const EvalPath& p : r.paths) {
      const EvalSummary& s = p.summary;
      out << (p.metric == DC_METRIC_TAU ? "tau" : "euclidean") << ',' << dc_plan_status_name(p.plan_status) << ','
          << p.plan_length << ',' << p.length << ',' << p.duration;
      for (int k = 0; k < 3; ++k) out << ',' << s.mean_goal[k] << ',' << s.max_goal[k];
      for (int k = 0; k < 3; ++k) out << ',' << s.mean_linear[k] << ',' << s.max_linear[k];
      out << ',' << s.both_visible << ',' << s.min_clearance << ',' << s.min_actor_distance << '\n';
    }
  }

  // The paper's three plots: distance to the desired framing along the path.
  const char* names[3] = {"position", "size", "view_angle"};
  const char* titles[3] = {"Screen position distance along the path", "Size distance along the path",
                           "View angle distance along the path"};
  // [against][metric]: solid full colours against the goal, dashed against the interpolation.
  const Rgb colours[2] = {{31, 79, 191}, {214, 39, 40}};
  const char* against_name[2] = {"to the goal framing", "to the start-goal interpolation"};
  for (int k = 0; k < 3; ++k) {
    std::vector<Series> series;
    for (int against = 0; against < 2; ++against)
      for (int m = 0; m < 2; ++m) {
        const EvalPath& p = r.paths[m];
        Series s;
        s.name = std::string(m == 0 ? "tau-space " : "Euclidean ") + against_name[against];
        s.colour = against == 0 ? colours[m] : lighter(colours[m], 0.35);
        if (against == 1) s.dash = {6, 4};
        for (const EvalSample& e : p.samples) {
          const dc_framing_metrics& d = against == 0 ? e.to_goal : e.to_linear;
          s.x.push_back(e.s);
          s.y.push_back(k == 0 ? d.position : k == 1 ? d.screen_size : d.view_angle);
        }
        series.push_back(std::move(s));
      }
    write_line_plot(file(std::string("distance_") + names[k] + ".svg"),
                    {titles[k], "fraction of the path length", "distance (0: the same, 2: opposite)"}, series);
  }
  {  // Visibility: how many actors are on screen and unoccluded.
    std::vector<Series> series;
    for (int m = 0; m < 2; ++m) {
      Series s;
      s.name = m == 0 ? "tau-space" : "Euclidean";
      s.colour = colours[m];
      for (const EvalSample& e : r.paths[m].samples) {
        s.x.push_back(e.s);
        s.y.push_back(e.visible[0] + e.visible[1] + (m == 0 ? 0.03 : -0.03));  // offset so both lines show
      }
      series.push_back(std::move(s));
    }
    PlotAxes axes{"Actors visible (on screen and unoccluded)", "fraction of the path length", "actors visible", 0, 2};
    write_line_plot(file("visibility.svg"), axes, series);
  }

  {  // Top view: roadmap coverage, actors with their safety circles, both plans and curves.
    TopView view(ctx, file("top_view.svg"), "Evaluation: tau-space and Euclidean paths from start to goal");
    for (int i = 0; i < 2; ++i) {
      const dc_vec3& a = r.actors[i];
      const Rgb c = actor_colour(i);
      view.ring(a, o.safety_distance, {{90, 90, 90}, 1, 1, {4, 3}});
      view.mark(Symbol::Disc, a, {c, 1, 1, {}}, 16);
      view.pen().line(view.px(a.x), view.py(a.y), view.px(a.x - 0.45 * std::sin(r.actor_yaw[i])),
                      view.py(a.y + 0.45 * std::cos(r.actor_yaw[i])), {{0, 0, 0}, 2, 1, {}});
      view.label(a, i == 0 ? "A" : "B", c);
    }
    view.legend(Symbol::Disc, {{90, 90, 90}, 1, 1, {}}, "actor (tick: facing)");
    view.legend(Symbol::Ring, {{90, 90, 90}, 1, 1, {4, 3}}, "safety distance d_S");
    for (int m = 0; m < 2; ++m) {
      const EvalPath& p = r.paths[m];
      if (!p.found()) continue;
      const Stroke plan{lighter(colours[m], 0.4), 1.5, 1, {5, 4}}, curve{colours[m], 3, 1, {}};
      view.path(p.plan_points, plan);
      std::vector<dc_vec3> pts;
      for (const EvalSample& e : p.samples) pts.push_back(e.position);
      view.path(pts, curve);
      for (const EvalSample& e : p.samples)
        if (!e.both_visible) view.mark(Symbol::Disc, e.position, {{0, 0, 0}, 1, 1, {}}, 6);
      view.legend(Symbol::Line, curve, p.name + ": smoothed path");
      view.legend(Symbol::Line, plan, p.name + ": roadmap plan");
    }
    view.legend(Symbol::Disc, {{0, 0, 0}, 1, 1, {}}, "an actor not visible there");
    view.mark(Symbol::Square, r.start.position, {{30, 30, 30}, 1, 1, {}}, 14);
    view.label(r.start.position, "start", {30, 30, 30}, Anchor::BottomRight);
    view.mark(Symbol::Diamond, r.goal.position, {{30, 30, 30}, 2.5, 1, {}}, 16);
    view.label(r.goal.position, "goal", {30, 30, 30}, Anchor::BottomRight);
    view.legend(Symbol::Square, {{30, 30, 30}, 1, 1, {}}, "start viewpoint");
    view.legend(Symbol::Diamond, {{30, 30, 30}, 2.5, 1, {}}, "goal viewpoint");
    view.finish();
  }

  {  // Shots along each path. The crosses are the goal framing's screen positions, which the
     // caption's distances measure against (Algorithm 1 at the goal may miss --screen by the
     // goal error, so --screen itself would not match a caption of 0 at the goal).
    const int w = 480, h = static_cast<int>(std::lround(480 / o.aspect)), cols = 5;
    std::vector<Prop> props(2);
    std::vector<ShotActor> actors(2);
    for (int i = 0; i < 2; ++i) {
      props[i].kind = Prop::Person;
      props[i].head = r.actors[i];
      props[i].floor_z = o.roadmap.floor_z;
      props[i].colour = actor_colour(i);
      actors[i] = {i == 0 ? "A" : "B", r.actors[i], actor_colour(i)};
    }
    std::vector<Image> views;
    for (int m = 0; m < 2; ++m) {
      const EvalPath& p = r.paths[m];
      for (int c = 0; c < cols; ++c) {
        if (!p.found()) {
          views.emplace_back(w, h, Rgb{25, 25, 25});
          continue;
        }
        const double s = static_cast<double>(c) / (cols - 1);
        const EvalSample& e = p.samples[static_cast<size_t>(std::lround(s * (p.samples.size() - 1)))];
        ShotCamera cam;
        cam.position = e.position;
        cam.yaw = e.yaw;
        cam.tilt = e.tilt;
        cam.fov_deg = o.fov_deg;
        cam.width = w;
        cam.height = h;
        Image img = render(ctx, cam, props);
        ShotOverlay ov;
        ov.title = p.name + ", " + fmt("%.0f%% of the path", 100 * e.s);
        ov.status = "vs goal framing (+): position " + fmt("%.2f", e.to_goal.position) + ", size " +
                    fmt("%.2f", e.to_goal.screen_size) + ", view " + fmt("%.2f", e.to_goal.view_angle) +
                    (e.both_visible ? "" : "; not both visible");
        ov.actors = actors;
        for (int i = 0; i < 2; ++i) {
          ov.wanted.push_back(r.goal.spec[i].screen);
          ov.wanted_of.push_back(actors[i].name + " at the goal");
        }
        ov.wanted_legend = "goal framing's screen position (the distances' reference)";
        ov.thirds = false;
        draw_overlay(img, cam, ov);
        img.save_png(file(std::string("shot_") + (m == 0 ? "tau" : "euclidean") + "_" + std::to_string(c) + ".png"));
        views.push_back(std::move(img));
      }
    }
    // Five columns: tau-space on the first row, Euclidean on the second.
    const int pad = 6;
    Image sheet(cols * w + (cols + 1) * pad, 2 * h + 3 * pad, {25, 25, 25});
    for (size_t k = 0; k < views.size(); ++k)
      sheet.paste(views[k], pad + static_cast<int>(k % cols) * (w + pad), pad + static_cast<int>(k / cols) * (h + pad));
    sheet.save_png(file("shots.png"));
  }
  return files;
}

void print_evaluation(const EvaluateOptions& o, const EvalResult& r) {
  std::printf("actors      A (%.2f, %.2f, %.2f)  B (%.2f, %.2f, %.2f), d_S %.2f m, FOV %.0f deg\n", r.actors[0].x,
              r.actors[0].y, r.actors[0].z, r.actors[1].x, r.actors[1].y, r.actors[1].z, o.safety_distance, o.fov_deg);
  const auto view = [](const char* name, const MeasuredFraming& f) {
    std::printf("%-11s (%.2f, %.2f, %.2f)  DTS alpha %.1f deg, phi %.2f, theta %.3f; A at (%.2f, %.2f) size %.3f, "
                "B at (%.2f, %.2f) size %.3f\n",
                name, f.position.x, f.position.y, f.position.z, f.dts.alpha / kDeg, f.dts.phi, f.dts.theta,
                f.spec[0].screen.x, f.spec[0].screen.y, f.spec[0].screen_size, f.spec[1].screen.x, f.spec[1].screen.y,
                f.spec[1].screen_size);
  };
  view("start", r.start);
  view("goal", r.goal);
  std::printf("goal error  %.3f: Algorithm 1's mean screen error against --screen at the goal (roll stays 0)\n",
              r.goal.orientation_error);
  std::printf("\n%-34s %14s %14s\n", "", r.paths[0].name.c_str(), r.paths[1].name.c_str());
  const auto row = [&](const std::string& label, auto get) {
    std::printf("%-34s", label.c_str());
    for (const EvalPath& p : r.paths) std::printf(" %14s", p.found() || label.rfind("plan", 0) == 0 ? get(p).c_str() : "-");
    std::printf("\n");
  };
  row("plan status", [](const EvalPath& p) { return std::string(dc_plan_status_name(p.plan_status)); });
  row("plan length (m)", [](const EvalPath& p) { return fmt("%.2f", p.plan_length); });
  row("plan points", [](const EvalPath& p) { return std::to_string(p.plan_points.size()); });
  row("path length (m, smoothed)", [](const EvalPath& p) { return fmt("%.2f", p.length); });
  row("duration (s)", [](const EvalPath& p) { return fmt("%.2f", p.duration); });
  const char* what[3] = {"screen position", "size", "view angle"};
  for (int against = 0; against < 2; ++against)
    for (int k = 0; k < 3; ++k) {
      const std::string label = std::string(against == 0 ? "to goal:   " : "to linear: ") + what[k] + " mean/max";
      row(label,
          [&](const EvalPath& p) {
            const EvalSummary& s = p.summary;
            return against == 0 ? fmt("%.3f", s.mean_goal[k]) + "/" + fmt("%.3f", s.max_goal[k])
                                : fmt("%.3f", s.mean_linear[k]) + "/" + fmt("%.3f", s.max_linear[k]);
          });
    }
  row("both actors visible", [](const EvalPath& p) { return fmt("%.1f%%", 100 * p.summary.both_visible); });
  row("min clearance (m)", [](const EvalPath& p) { return fmt("%.3f", p.summary.min_clearance); });
  row("closest to an actor's head (m)", [](const EvalPath& p) { return fmt("%.3f", p.summary.min_actor_distance); });
  std::printf("(distances: 0 = matching, 2 = opposite; means over both actors and %d samples uniform in arc length)\n",
              o.samples);
}

}  // namespace host
