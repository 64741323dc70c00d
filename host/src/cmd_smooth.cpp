// dronecine-host smooth POINTS.csv|json [-o curve.csv] [--svg plot.svg]
// dronecine-host follow POINTS.csv|json [--gusts M/S2] [--seed N] [--time-free SPEED]
//
// POINTS: key points with optional portal disks, as the roadmap planner gives them.
//   CSV, one per line: x,y,z[,nx,ny,nz,radius]   (blank lines, '#' comments and a header allowed)
//   JSON: {"points": [{"p": [x, y, z], "normal": [nx, ny, nz], "radius": r}, ...]}
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "command.hpp"
#include "draw.hpp"
#include "sim/quadrotor.hpp"

namespace host {
namespace {

struct KeyPoints {
  std::vector<dc_vec3> points;
  std::vector<dc_portal> portals;
  bool has_portals = false;
};

dc_vec3 json_vec3(const nlohmann::json& j, const std::string& what) {
  if (!j.is_array() || j.size() != 3) throw HostError(what + " must be an array [x, y, z]");
  return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
}

KeyPoints load_json(std::ifstream& in, const std::string& path) {
  KeyPoints k;
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const std::exception& e) {
    throw HostError("'" + path + "' is not valid JSON: " + e.what());
  }
  if (!j.contains("points") || !j["points"].is_array()) throw HostError("'" + path + "' needs a \"points\" array");
  for (const auto& p : j["points"]) {
    k.points.push_back(json_vec3(p.at("p"), "\"p\""));
    dc_portal portal{k.points.back(), {1, 0, 0}, 0, -1, -1};
    if (p.contains("normal")) portal.normal = json_vec3(p["normal"], "\"normal\""), k.has_portals = true;
    portal.radius = p.value("radius", 0.0);
    k.portals.push_back(portal);
  }
  return k;
}

KeyPoints load_csv(std::ifstream& in, const std::string& path) {
  KeyPoints k;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (line.empty() || line[0] == '#') continue;
    for (char& c : line) c = c == ',' ? ' ' : c;
    std::istringstream fields(line);
    std::vector<double> v;
    for (double x; fields >> x;) v.push_back(x);
    if (v.empty() && number == 1) continue;  // a header line
    if (!fields.eof() || (v.size() != 3 && v.size() != 7))
      throw HostError(path + ":" + std::to_string(number) + ": expected x,y,z or x,y,z,nx,ny,nz,radius");
    k.points.push_back({v[0], v[1], v[2]});
    dc_portal portal{k.points.back(), {1, 0, 0}, 0, -1, -1};
    if (v.size() == 7) portal.normal = {v[3], v[4], v[5]}, portal.radius = v[6], k.has_portals = true;
    k.portals.push_back(portal);
  }
  return k;
}

KeyPoints load_points(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw HostError("cannot open '" + path + "'");
  const bool json = path.size() > 5 && path.substr(path.size() - 5) == ".json";
  return json ? load_json(in, path) : load_csv(in, path);
}

dc_trajectory_id smooth_points(const Context& ctx, const KeyPoints& k, const dc_trajectory_settings& s) {
  dc_trajectory_id id{};
  ctx.check(dc_trajectory_smooth(ctx.get(), k.points.data(), k.has_portals ? k.portals.data() : nullptr,
                                 static_cast<int32_t>(k.points.size()), &s, &id),
            "smoothing the key points");
  return id;
}

dc_trajectory_info info_of(const Context& ctx, dc_trajectory_id id) {
  dc_trajectory_info info{};
  info.size = sizeof info;
  ctx.check(dc_trajectory_get_info(ctx.get(), id, &info), "reading the trajectory");
  return info;
}

const char* status_text(int32_t s) {
  switch (s) {
    case DC_SMOOTH_OPTIMAL: return "optimal";
    case DC_SMOOTH_APPROXIMATE: return "approximate (best feasible iterate)";
    case DC_SMOOTH_SOLVER_FAILED: return "solver failed (curve through the given points)";
    default: return "not optimised";
  }
}

void write_csv(const std::string& path, const std::vector<dc_trajectory_sample>& samples) {
  std::ofstream out(path);
  if (!out) throw HostError("cannot write '" + path + "'");
  out << "t,x,y,z,vx,vy,vz,ax,ay,az,speed\n";
  for (const auto& s : samples)
    out << s.t << ',' << s.position.x << ',' << s.position.y << ',' << s.position.z << ',' << s.velocity.x << ','
        << s.velocity.y << ',' << s.velocity.z << ',' << s.acceleration.x << ',' << s.acceleration.y << ','
        << s.acceleration.z << ',' << std::hypot(s.velocity.x, s.velocity.y, s.velocity.z) << '\n';
}

// Top view: the given key points and portals (as their chord in the XY plane) in grey, the
// optimised key points in blue, the curve coloured by speed.
void write_svg(const std::string& path, const KeyPoints& k, const std::vector<dc_vec3>& optimised,
               const std::vector<dc_trajectory_sample>& samples, double max_speed) {
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (const auto& s : samples) x0 = std::min(x0, s.position.x), x1 = std::max(x1, s.position.x), y0 = std::min(y0, s.position.y), y1 = std::max(y1, s.position.y);
  for (const auto& p : k.portals) {
    x0 = std::min(x0, p.centre.x - p.radius), x1 = std::max(x1, p.centre.x + p.radius);
    y0 = std::min(y0, p.centre.y - p.radius), y1 = std::max(y1, p.centre.y + p.radius);
  }
  x0 -= 0.5, y0 -= 0.5, x1 += 0.5, y1 += 0.5;
  const double scale = 700 / std::max({x1 - x0, y1 - y0, 1e-6}), left = 60, top = 40;
  const double w = (x1 - x0) * scale, h = (y1 - y0) * scale;
  const auto X = [&](double x) { return left + (x - x0) * scale; };
  const auto Y = [&](double y) { return top + (y1 - y) * scale; };
  VectorFile file(path, left + w + 280, top + h + 60);
  Pen& pen = file.pen();
  pen.text(left, 10, "Smoothed trajectory (top view)", {15, {0, 0, 0}, true, Anchor::TopLeft, 0, {}});
  const Stroke axis{{40, 40, 40}, 1.2, 1, {}}, portal{{150, 150, 150}, 3, 1, {}};
  const TextStyle tick{11, {50, 50, 50}, false, Anchor::Top, 0, {}};
  for (double v : nice_ticks(x0, x1, 8)) {
    pen.line(X(v), top + h, X(v), top + h + 5, axis);
    pen.text(X(v), top + h + 7, tick_label(v, nice_step(x1 - x0, 8)), tick);
  }
  TextStyle yt = tick;
  yt.anchor = Anchor::Right;
  for (double v : nice_ticks(y0, y1, 8)) {
    pen.line(left - 5, Y(v), left, Y(v), axis);
    pen.text(left - 8, Y(v), tick_label(v, nice_step(y1 - y0, 8)), yt);
  }
  pen.frame(left, top, w, h, axis);
  pen.text(left + w / 2, top + h + 24, "x (m)", {12, {20, 20, 20}, false, Anchor::Top, 0, {}});
  pen.text(left - 8, top - 6, "y (m)", {12, {20, 20, 20}, false, Anchor::BottomRight, 0, {}});
  for (size_t i = 0; i < k.portals.size(); ++i) {
    const auto& p = k.portals[i];
    const double nx = p.normal.x, ny = p.normal.y, nn = std::hypot(nx, ny);
    if (k.has_portals && p.radius > 0 && nn > 0 && i > 0 && i + 1 < k.portals.size()) {
      const double dx = -ny / nn * p.radius, dy = nx / nn * p.radius;
      pen.line(X(p.centre.x - dx), Y(p.centre.y - dy), X(p.centre.x + dx), Y(p.centre.y + dy), portal);
    }
    pen.disc(X(k.points[i].x), Y(k.points[i].y), 3, {150, 150, 150});
  }
  const auto speed_colour = [&](double f) { return Rgb{static_cast<uint8_t>(255 * f), 40, static_cast<uint8_t>(255 * (1 - f))}; };
  for (size_t i = 1; i < samples.size(); ++i) {
    const auto &a = samples[i - 1].position, &b = samples[i].position;
    const auto& v = samples[i].velocity;
    pen.line(X(a.x), Y(a.y), X(b.x), Y(b.y), {speed_colour(std::min(1.0, std::hypot(v.x, v.y, v.z) / max_speed)), 2, 1, {}});
  }
  for (const auto& p : optimised) pen.disc(X(p.x), Y(p.y), 4, {0, 102, 204});
  pen.legend(left + w + 14, top,
             {{Symbol::Disc, {{150, 150, 150}, 1, 1, {}}, "input point"},
              {Symbol::Line, portal, "portal (the curve passes through it)"},
              {Symbol::Disc, {{0, 102, 204}, 1, 1, {}}, "optimised key point"},
              {Symbol::Line, {speed_colour(0), 2, 1, {}}, "curve, at rest"},
              {Symbol::Line, {speed_colour(0.5), 2, 1, {}}, "curve, half the speed limit"},
              {Symbol::Line, {speed_colour(1), 2, 1, {}}, "curve, at the speed limit"}},
             Anchor::TopLeft);
  file.finish();
}

std::vector<dc_trajectory_sample> sample(const Context& ctx, dc_trajectory_id id, double duration) {
  std::vector<dc_trajectory_sample> s(static_cast<size_t>(std::max(2.0, std::ceil(duration * 50) + 1)));
  ctx.check(dc_trajectory_sample_uniform(ctx.get(), id, static_cast<int32_t>(s.size()), s.data()), "sampling");
  return s;
}

std::vector<dc_vec3> key_points_of(const Context& ctx, dc_trajectory_id id) {
  int32_t n = 0;
  dc_trajectory_get_key_points(ctx.get(), id, nullptr, nullptr, 0, &n);  // DC_ERROR_CAPACITY: gives n
  dc_last_error(ctx.get());
  std::vector<dc_vec3> pts(static_cast<size_t>(n));
  ctx.check(dc_trajectory_get_key_points(ctx.get(), id, pts.data(), nullptr, n, &n), "reading key points");
  return pts;
}

void add_limits(CLI::App& app, dc_trajectory_settings& s) {
  app.add_option("--max-speed", s.max_speed, "speed limit (m/s)");
  app.add_option("--max-acceleration", s.max_acceleration, "acceleration limit (m/s^2)");
  app.add_option("--nominal-speed", s.nominal_speed, "cruise speed for the time allocation (m/s)");
  // Parsed while CLI11 parses, so a bad value must be CLI11's error, not ours.
  const auto vec3_into = [](dc_vec3& out, const char* option) {
    return [&out, option](const std::string& v) {
      try {
        out = parse_vec3(v, option);
      } catch (const HostError& e) {
        throw CLI::ValidationError(option, e.what());
      }
    };
  };
  app.add_option_function<std::string>("--start-velocity", vec3_into(s.start_velocity, "--start-velocity"),
                                       "x,y,z: the curve's velocity at the first key point (m/s; default 0, at rest)");
  app.add_option_function<std::string>("--start-acceleration", vec3_into(s.start_acceleration, "--start-acceleration"),
                                       "x,y,z: the curve's acceleration at the first key point (m/s^2; default 0)");
  const std::map<std::string, int32_t> solvers{{"interior-point", DC_SMOOTH_SOLVER_INTERIOR_POINT},
                                               {"ipopt", DC_SMOOTH_SOLVER_IPOPT}};
  app.add_option("--solver", s.solver, "portal optimiser: interior-point (default) or ipopt (the reference)")
      ->transform(CLI::CheckedTransformer(solvers, CLI::ignore_case));
}

const Register smooth_reg{{"smooth", "Smooth key points into a C4 trajectory (portal-constrained jerk minimisation)",
                           [](CLI::App& app) {
                             struct Opts {
                               std::string points, csv = "curve.csv", svg;
                               dc_trajectory_settings s = dc_default_trajectory_settings();
                               int interpolate_only = 0;
                             };
                             auto o = std::make_shared<Opts>();
                             app.add_option("points", o->points, "key points, CSV or JSON")->required();
                             app.add_option("-o,--output", o->csv, "CSV of the sampled curve (50 Hz)");
                             app.add_option("--svg", o->svg, "top-view SVG plot");
                             app.add_flag("--interpolate-only", o->interpolate_only, "do not move key points");
                             add_limits(app, o->s);
                             return [o] {
                               Context ctx;
                               const KeyPoints k = load_points(o->points);
                               o->s.optimise = o->interpolate_only ? 0 : 1;
                               const auto id = smooth_points(ctx, k, o->s);
                               const auto info = info_of(ctx, id);
                               const auto samples = sample(ctx, id, info.duration);
                               write_csv(o->csv, samples);
                               if (!o->svg.empty()) write_svg(o->svg, k, key_points_of(ctx, id), samples, o->s.max_speed);
                               std::printf("%d segments, %s after %d iterations\n", info.segment_count,
                                           status_text(info.status), info.iterations);
                               std::printf("jerk integral %.4g -> %.4g (%.1f%% of the interpolating curve)\n",
                                           info.jerk_interpolating, info.jerk_optimised,
                                           info.jerk_interpolating > 0 ? 100 * info.jerk_optimised / info.jerk_interpolating : 100.0);
                               std::printf("duration %.2f s, length %.2f m, peak speed %.2f m/s, peak acceleration %.2f m/s^2%s\n",
                                           info.duration, info.length, info.peak_speed, info.peak_acceleration,
                                           info.retimed ? " (re-timed to respect the limits)" : "");
                               std::printf("wrote %s%s%s\n", o->csv.c_str(), o->svg.empty() ? "" : " and ", o->svg.c_str());
                               return 0;
                             };
                           }}};

struct FlightStats {
  double mean = 0, max = 0, time = 0;
};

// Flies the simulated quadrotor with dc_controller_step, time-bound (the reference is the
// curve at the current time) or time-free (a follower's goal at a constant requested speed).
// initial_speed: time-free only, the drone starts already flying along the curve's start
// tangent, as when the director hands it a replanned curve.
FlightStats fly(const Context& ctx, dc_trajectory_id id, const dronecine::sim::QuadrotorParams& params,
                const dc_controller_settings& cs, double time_free_speed, double initial_speed) {
  const auto info = info_of(ctx, id);
  dc_trajectory_sample start{}, ahead{};
  ctx.check(dc_trajectory_evaluate(ctx.get(), id, 0, &start), "evaluating");
  // The curve starts at rest, so its direction is that of a point a little way along.
  ctx.check(dc_trajectory_evaluate(ctx.get(), id, std::min(0.05, info.duration / 100), &ahead), "evaluating");
  dronecine::sim::QuadrotorState init;
  init.position = {start.position.x, start.position.y, start.position.z};
  const dronecine::sim::Vec3 lead(ahead.position.x - start.position.x, ahead.position.y - start.position.y,
                  ahead.position.z - start.position.z);
  if (time_free_speed > 0 && lead.norm() > 0) init.velocity = lead.normalized() * initial_speed;
  dronecine::sim::Quadrotor drone(params, init);
  dc_follower_id follower{};
  if (time_free_speed > 0) {
    auto fs = dc_default_follower_settings();
    fs.initial_speed = initial_speed;
    ctx.check(dc_follower_create(ctx.get(), id, &fs, &follower), "creating the follower");
  }
  FlightStats f;
  int n = 0;
  const double limit = time_free_speed > 0 ? 10 * info.duration + 60 : info.duration + 2;
  for (double t = 0; t < limit; t += cs.period, ++n) {
    const dc_drone_state m = drone.measured();
    dc_reference ref{};
    double error = 0;
    if (time_free_speed > 0) {
      dc_follow_goal g{};
      ctx.check(dc_follower_step(ctx.get(), follower, cs.period, m.position, time_free_speed, DC_FOLLOW_SPEED, &g), "following");
      ref = dc_reference{g.position, g.velocity, g.acceleration, {0, 0, 0}, 0, 0, 0};
      const auto p = drone.state().position;
      error = std::hypot(p.x() - g.position.x, p.y() - g.position.y, p.z() - g.position.z);
      if (g.finished && error < 0.05) break;
    } else {
      dc_trajectory_sample s{};
      ctx.check(dc_trajectory_evaluate(ctx.get(), id, t, &s), "evaluating");
      ref = dc_reference{s.position, s.velocity, s.acceleration, s.jerk, 0, 0, 0};
      const auto p = drone.state().position;
      error = std::hypot(p.x() - s.position.x, p.y() - s.position.y, p.z() - s.position.z);
    }
    f.mean += error, f.max = std::max(f.max, error);
    dc_command cmd{};
    ctx.check(dc_controller_step(ctx.get(), &cs, &m, &ref, &cmd), "controlling");
    drone.advance(cmd, cs.period);
    f.time = t;
  }
  f.mean /= std::max(n, 1);
  return f;
}

const Register follow_reg{{"follow", "Fly the simulated quadrotor along a smoothed trajectory with the LQR; report tracking error",
                           [](CLI::App& app) {
                             struct Opts {
                               std::string points;
                               dc_trajectory_settings s = dc_default_trajectory_settings();
                               double gusts = 0.05, time_free = 0, initial_speed = 0;
                               uint64_t seed = 1;
                             };
                             auto o = std::make_shared<Opts>();
                             app.add_option("points", o->points, "key points, CSV or JSON")->required();
                             app.add_option("--gusts", o->gusts, "wind gust standard deviation (m/s^2)");
                             app.add_option("--seed", o->seed, "gust random seed");
                             app.add_option("--time-free", o->time_free, "follow time-free at this speed (m/s) instead of on time");
                             app.add_option("--initial-speed", o->initial_speed,
                                            "time-free: the drone starts flying along the curve at this speed (m/s)")
                                 ->check(CLI::Range(0.0, 100.0));
                             add_limits(app, o->s);
                             return [o] {
                               Context ctx;
                               const auto id = smooth_points(ctx, load_points(o->points), o->s);
                               const auto cs = dc_default_controller_settings();
                               auto params = dronecine::sim::params_from(cs);
                               params.gust_stddev = o->gusts;
                               params.seed = o->seed;
                               const auto f = fly(ctx, id, params, cs, o->time_free, o->initial_speed);
                               const auto info = info_of(ctx, id);
                               std::printf("%s flight of %.1f s along %.1f m: tracking error mean %.3f m, max %.3f m\n",
                                           o->time_free > 0 ? "time-free" : "time-bound", f.time, info.length, f.mean, f.max);
                               return f.max < 0.4 ? 0 : 2;
                             };
                           }}};

}  // namespace
}  // namespace host
