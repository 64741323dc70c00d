#include "run_loop.hpp"

#include "plan_explain.hpp"
#include "planning.hpp"
#include "roadmap_host.hpp"
#include "safety_report.hpp"
#include "scenario_keys.hpp"
#include "shot.hpp"
#include "start_checks.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>

namespace host {

namespace {

constexpr double kDeg = M_PI / 180;

dc_vec3 v3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

double seg_distance(const dc_vec3& p, const dc_vec3& a, const dc_vec3& b) {
  const double abx = b.x - a.x, aby = b.y - a.y, abz = b.z - a.z;
  const double len2 = abx * abx + aby * aby + abz * abz;
  double t = len2 > 0 ? ((p.x - a.x) * abx + (p.y - a.y) * aby + (p.z - a.z) * abz) / len2 : 0;
  t = std::clamp(t, 0.0, 1.0);
  const double dx = a.x + t * abx - p.x, dy = a.y + t * aby - p.y, dz = a.z + t * abz - p.z;
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

double polyline_distance(const dc_vec3& p, const std::vector<dc_vec3>& line) {
  double best = INFINITY;
  for (size_t i = 0; i + 1 < line.size(); ++i) best = std::min(best, seg_distance(p, line[i], line[i + 1]));
  return best;
}

template <typename T>
T num(const nlohmann::json& j, const char* key, T fallback, const std::string& where) {
  if (!j.contains(key)) return fallback;
  if (!j[key].is_number()) throw HostError(where + ": \"" + key + "\" must be a number, got " + j[key].dump());
  return j[key].get<T>();
}

void hash_bytes(uint64_t& h, const void* p, size_t n) {
  const auto* c = static_cast<const unsigned char*>(p);
  for (size_t i = 0; i < n; ++i) h = (h ^ c[i]) * 1099511628211ull;
}

}  // namespace

int find_drone(const std::vector<RunDrone>& drones, const std::string& name) {
  for (size_t i = 0; i < drones.size(); ++i)
    if (drones[i].name == name) return static_cast<int>(i);
  return -1;
}

int find_target(const std::vector<RunTarget>& targets, const std::string& name) {
  for (size_t i = 0; i < targets.size(); ++i)
    if (targets[i].name == name) return static_cast<int>(i);
  return -1;
}

ScenarioRun::ScenarioRun(const Context& ctx, const Scenario& sc, bool quiet, bool simulate)
    : ctx_(ctx), sc_(sc), simulate_(simulate) {
  const auto& d = sc.doc;
  validate_scenario(d, sc.path);  // after this, every key has its documented type and range
  dt_ = num(d, "dt", 1.0 / 30, "scenario");
  duration_ = num(d, "duration", 20.0, "scenario");
  if (!(dt_ > 0 && dt_ <= 0.2)) throw HostError("scenario \"dt\" must be in (0, 0.2] s");
  if (!(duration_ > 0 && duration_ <= 3600)) throw HostError("scenario \"duration\" must be in (0, 3600] s");
  load_scenario_scene(ctx, sc);
  check_starts_static(ctx, d, sc.path);
  dc_scene_info info{};
  info.size = sizeof info;
  ctx.check(dc_scene_get_info(ctx.get(), &info), "dc_scene_get_info");
  floor_z_ = info.floor_z;
  load_roadmap(quiet);
  apply_scenario_safety(ctx, d);
  apply_scenario_director(ctx, d);
  if (d.contains("framings"))
    ctx.check(dc_framing_library_load(ctx.get(), sc.resolve(d["framings"].get<std::string>()).c_str()),
              "loading the framing library");
  load_targets();
  load_obstacles();
  load_drones();
  for (const auto& e : d.value("timeline", nlohmann::json::array())) {
    if (!e.contains("t") || !e["t"].is_number()) throw HostError("timeline entries need a number \"t\": " + e.dump());
    timeline_.push_back({e["t"].get<double>(), e, false});
  }
  std::stable_sort(timeline_.begin(), timeline_.end(), [](const auto& a, const auto& b) { return a.t < b.t; });
  for (const auto& s : d.value("shots", nlohmann::json::array()))
    shots_.push_back({s.at("t").get<double>(), s.value("name", "t" + std::to_string(static_cast<int>(s.at("t").get<double>() * 10)))});
  move_world(0);
}

void ScenarioRun::load_roadmap(bool quiet) {
  const auto r = sc_.doc.value("roadmap", nlohmann::json::object());
  dc_roadmap_settings rs = dc_default_roadmap_settings();
  rs.seed = r.value("seed", rs.seed);
  rs.drone_radius = r.value("drone_radius", rs.drone_radius);
  rs.max_sphere_radius = r.value("max_sphere_radius", rs.max_sphere_radius);
  rs.coverage_samples = r.value("coverage_samples", rs.coverage_samples);
  const std::string scene_file = sc_.resolve(sc_.doc["scene"]["file"].get<std::string>());
  const std::string cache = r.contains("cache") ? sc_.resolve(r["cache"].get<std::string>()) : scene_file + ".dcrm";
  const auto t0 = std::chrono::steady_clock::now();
  roadmap_summary_ = build_roadmap(ctx_, rs, cache, quiet);
  roadmap_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

void ScenarioRun::load_targets() {
  for (const auto& j : sc_.doc.value("targets", nlohmann::json::array())) {
    RunTarget t;
    t.name = j.value("name", "T" + std::to_string(targets_.size()));
    try {
      t.track = sim::TargetTrack::from_json(j, sc_.directory);
    } catch (const std::exception& e) {
      throw HostError("target '" + t.name + "': " + e.what());
    }
    t.yaw = j.value("yaw_deg", 0.0) * kDeg;
    ctx_.check(dc_target_add(ctx_.get(), v3(t.track.position(0)), t.yaw, &t.id), "adding target " + t.name);
    targets_.push_back(std::move(t));
  }
}

void ScenarioRun::load_obstacles() {
  for (const auto& j0 : sc_.doc.value("obstacles", nlohmann::json::array())) {
    nlohmann::json j = j0;
    if (!j.contains("waypoints") && j.contains("centre")) j["waypoints"] = {{{"p", j["centre"]}, {"t", 0}}};
    try {
      auto o = sim::ScriptedObstacle::from_json(j);
      dc_obstacle_desc desc = o.shape;
      desc.centre = o.centre(0);
      dc_obstacle_id id;
      ctx_.check(dc_obstacle_add(ctx_.get(), &desc, &id), "adding obstacle " + std::to_string(obstacles_.size()));
      obstacles_.push_back({id, std::move(o)});
      check_starts_obstacle(ctx_, sc_.doc, sc_.path, static_cast<int>(obstacles_.size()) - 1);
    } catch (const std::invalid_argument& e) {
      throw HostError("obstacle " + std::to_string(obstacles_.size()) + ": " + e.what());
    }
  }
}

void ScenarioRun::load_drones() {
  for (const auto& j : sc_.doc.value("drones", nlohmann::json::array())) {
    RunDrone d;
    d.name = j.value("name", "drone" + std::to_string(drones_.size()));
    const std::string where = "drone '" + d.name + "'";
    dc_drone_settings s = dc_default_drone_settings();
    s.fov_h = num(j, "fov_deg", s.fov_h / kDeg, where) * kDeg;
    if (j.contains("tilt_deg")) {
      s.tilt_min = j["tilt_deg"].at(0).get<double>() * kDeg;
      s.tilt_max = j["tilt_deg"].at(1).get<double>() * kDeg;
    }
    s.safety_distance = num(j, "safety_distance", s.safety_distance, where);
    s.radius = num(j, "radius", s.radius, where);
    s.max_speed = num(j, "max_speed", s.max_speed, where);
    s.max_acceleration = num(j, "max_acceleration", s.max_acceleration, where);
    s.role = j.value("role", std::string("master")) == "slave" ? DC_ROLE_SLAVE : DC_ROLE_MASTER;
    s.control.gimbal_min = s.tilt_min;
    s.control.gimbal_max = s.tilt_max;
    s.control.has_gimbal = s.tilt_max > s.tilt_min ? 1 : 0;
    sim::QuadrotorState q0;
    q0.position = [&] {
      const dc_vec3 p = json_vec3(j.at("start"), where + " start");
      return Eigen::Vector3d(p.x, p.y, p.z);
    }();
    q0.yaw = num(j, "yaw_deg", 0.0, where) * kDeg;
    q0.gimbal_tilt = std::clamp(0.0, s.tilt_min, s.tilt_max);
    auto params = sim::params_from(s.control);
    params.floor_z = floor_z_;
    params.seed = sc_.doc.value("seed", 1) + drones_.size();
    params.gust_stddev = sc_.doc.value("wind_gusts", 0.0);
    d.quad = std::make_unique<sim::Quadrotor>(params, q0);
    d.state = d.quad->measured();
    d.gimbal_tilt = q0.gimbal_tilt;
    if (!simulate_) d.quad.reset();  // external drones are measured, not integrated
    ctx_.check(dc_drone_add(ctx_.get(), &s, &d.state, &d.id), "adding " + where);
    d.settings = s;
    dc_safety_settings safety = dc_default_safety_settings();
    ctx_.check(dc_safety_get(ctx_.get(), &safety), "dc_safety_get");
    d.samples.safety.radius = s.radius;
    d.samples.safety.margin = safety.margin;
    drones_.push_back(std::move(d));
  }
  if (drones_.empty()) throw HostError("scenario '" + sc_.path + "' has no \"drones\"");
}

dc_view_request ScenarioRun::view_from(const nlohmann::json& j, RunDrone& d) {
  dc_view_request v = dc_default_view_request();
  const auto names = j.at("targets");
  if (!names.is_array() || names.empty() || names.size() > 2) throw HostError("\"targets\" must list 1 or 2 target names");
  v.target_count = static_cast<int32_t>(names.size());
  d.framed_targets.clear();
  for (size_t i = 0; i < names.size(); ++i) {
    const int k = find_target(targets_, names[i].get<std::string>());
    if (k < 0) throw HostError("unknown target '" + names[i].get<std::string>() + "' in the timeline");
    v.targets[i] = targets_[k].id;
    d.framed_targets.push_back(k);
  }
  if (j.contains("screen"))
    for (size_t i = 0; i < names.size(); ++i) v.screen[i] = {j["screen"].at(i).at(0).get<double>(), j["screen"].at(i).at(1).get<double>()};
  if (v.target_count == 1 && !j.contains("screen")) v.screen[0] = {0, 0.15};
  v.phi = j.value("phi", v.phi);
  v.theta = j.value("theta", v.theta);
  v.distance = j.value("distance", v.distance);
  v.occlusion_weight = j.value("occlusion_weight", v.occlusion_weight);
  v.view_tolerance = j.value("view_tolerance", v.view_tolerance);
  return v;
}

void ScenarioRun::fire(const nlohmann::json& e) {
  if (e.contains("make_master")) {
    const int i = find_drone(drones_, e["make_master"].get<std::string>());
    if (i < 0) throw HostError("timeline: unknown drone '" + e["make_master"].get<std::string>() + "'");
    ctx_.check(dc_drone_make_master(ctx_.get(), drones_[i].id), "switching master to " + drones_[i].name);
    return;
  }
  const int i = find_drone(drones_, e.value("drone", drones_.front().name));
  if (i < 0) throw HostError("timeline: unknown drone '" + e.value("drone", std::string()) + "'");
  RunDrone& d = drones_[i];
  if (e.contains("framing")) {
    const dc_view_request v = view_from(e["framing"], d);
    ctx_.check(dc_drone_request_framing(ctx_.get(), d.id, &v), "framing request for " + d.name);
    char name[64];
    std::snprintf(name, sizeof name, "framing request at t = %.1f s", e.value("t", t_));
    d.request = name;
    d.warned_infeasible = false;
    d.warned_outpaced = false;
  } else if (e.contains("sketch")) {
    const auto& s = e["sketch"];
    std::vector<dc_vec3> pts;
    for (const auto& p : s.at("points")) pts.push_back(json_vec3(p, "sketch point"));
    dc_view_request v;
    const bool frame = s.contains("targets");
    if (frame) v = view_from(s, d);
    ctx_.check(dc_drone_request_sketch(ctx_.get(), d.id, pts.data(), static_cast<int32_t>(pts.size()), frame ? &v : nullptr),
               "sketch request for " + d.name);
    ctx_.check(dc_drone_set_speed_input(ctx_.get(), d.id, s.value("speed", 1.0)), "speed input for " + d.name);
  } else if (e.contains("speed")) {
    ctx_.check(dc_drone_set_speed_input(ctx_.get(), d.id, e["speed"].get<double>()), "speed input for " + d.name);
  } else if (e.contains("hold")) {
    ctx_.check(dc_drone_request_hold(ctx_.get(), d.id), "hold for " + d.name);
  } else {
    throw HostError("timeline entry does nothing: " + e.dump());
  }
}

std::vector<dc_obstacle_id> ScenarioRun::obstacle_ids() const {
  std::vector<dc_obstacle_id> ids;
  for (const auto& o : obstacles_) ids.push_back(o.first);
  return ids;
}

void ScenarioRun::move_world(double t) {
  for (auto& tg : targets_) {
    const Eigen::Vector3d p = tg.track.position(t), v = tg.track.velocity(t);
    if (std::hypot(v.x(), v.y()) > 0.2) tg.yaw = std::atan2(-v.x(), v.y());  // actors face where they walk
    ctx_.check(dc_target_set_pose(ctx_.get(), tg.id, v3(p), tg.yaw, v3(v)), "moving target " + tg.name);
    if (tg.path.empty() || std::hypot(tg.path.items().back().x - p.x(), tg.path.items().back().y - p.y()) > 0.05)
      tg.path.push(v3(p));
  }
  for (auto& [id, o] : obstacles_)
    ctx_.check(dc_obstacle_set_pose(ctx_.get(), id, o.centre(t), o.shape.yaw, o.velocity(t)), "moving an obstacle");
}

std::vector<dc_drone_output> ScenarioRun::director_step(double dt) {
  move_world(t_);
  for (auto& e : timeline_)
    if (!e.done && e.t <= t_ + 1e-9) {
      e.done = true;
      try {
        fire(e.what);
      } catch (const HostError& err) {
        throw HostError("timeline entry at t = " + std::to_string(e.t) + " s (" + e.what.dump() + "): " + err.what());
      }
    }
  std::vector<dc_tracked_drone> tracked;
  for (const auto& d : drones_)
    if (d.tracked) tracked.push_back({d.id, d.state, d.gimbal_tilt});
  if (lockstep_) ctx_.check(dc_director_wait_for_plans(ctx_.get(), 600.0), "dc_director_wait_for_plans");
  ctx_.check(dc_step(ctx_.get(), dt, tracked.data(), static_cast<int32_t>(tracked.size())), "dc_step");
  const dc_drone_output* out = nullptr;
  int32_t n = 0;
  ctx_.check(dc_step_results(ctx_.get(), &out, &n), "dc_step_results");
  return std::vector<dc_drone_output>(out, out + n);  // copied: record() makes further calls
}

void ScenarioRun::tick() {
  if (!simulate_) throw HostError("tick() is for simulated drones; external drones use step_external()");
  const auto results = director_step(dt_);
  for (const auto& o : results)
    for (size_t i = 0; i < drones_.size(); ++i)
      if (drones_[i].id.index == o.id.index && drones_[i].id.generation == o.id.generation) {
        record(static_cast<int>(i), o);
        auto& d = drones_[i];
        d.quad->advance(o.command, dt_);
        d.state = d.quad->measured();
        d.gimbal_tilt = d.quad->state().gimbal_tilt;
        const auto& s = d.quad->state();
        hash_bytes(hash_, s.position.data(), 3 * sizeof(double));
        hash_bytes(hash_, &s.yaw, sizeof s.yaw);
      }
  t_ += dt_;
}

std::vector<std::optional<dc_command>> ScenarioRun::step_external(double t, double dt,
                                                                  const std::vector<std::optional<dc_drone_state>>& states) {
  if (simulate_) throw HostError("step_external() is for external drones");
  if (!(dt > 0)) throw HostError("step_external needs dt > 0");
  t_ = t;
  for (size_t i = 0; i < drones_.size(); ++i) {
    drones_[i].tracked = i < states.size() && states[i].has_value();
    if (drones_[i].tracked) drones_[i].state = *states[i];
  }
  const auto results = director_step(std::min(dt, 1.0));
  std::vector<std::optional<dc_command>> commands(drones_.size());
  for (const auto& o : results)
    for (size_t i = 0; i < drones_.size(); ++i)
      if (drones_[i].id.index == o.id.index && drones_[i].id.generation == o.id.generation) {
        record(static_cast<int>(i), o);
        if (drones_[i].tracked) commands[i] = o.command;  // untracked: the link hovers it
      }
  return commands;
}

void ScenarioRun::record(int i, const dc_drone_output& out) {
  RunDrone& d = drones_[i];
  Sample s;
  s.t = t_;
  s.state = d.state;
  s.gimbal_tilt = d.gimbal_tilt;
  s.out = out;
  if (out.replanned && out.plan_status != d.last_plan_status &&
      (out.plan_status == DC_PLAN_INVALID_START || out.plan_status == DC_PLAN_INVALID_GOAL))
    std::fprintf(stderr, "  drone %s at t = %.1f s: %s\n", d.name.c_str(), t_,
                 explain_plan_status(ctx_, out.plan_status, out.plan_status == DC_PLAN_INVALID_GOAL ? out.viewpoint : d.state.position,
                                     d.settings.radius, obstacle_ids()).c_str());
  if (out.replanned) d.last_plan_status = out.plan_status;
  if (out.framing_feasible == 0 && !d.warned_infeasible && !d.request.empty()) {
    // Said once per request, when the director first reports it (the step after the request).
    std::printf("  warning    %s: %s of %s cannot be realised within 0.02: best mean screen error %.3f\n", d.name.c_str(),
                d.request.c_str(), d.name.c_str(), out.framing_best_residual);
    d.warned_infeasible = true;
  }
  if (out.mode == DC_MODE_FRAMING && out.viewpoint_speed > d.settings.max_speed) {
    if (d.outpaced_since < 0) d.outpaced_since = t_;
    d.outpaced_s += dt_;
    if (!d.warned_outpaced && !d.request.empty() && t_ - d.outpaced_since >= kOutpacedWarnTime) {
      std::printf("  warning    %s: %s: the targets move its viewpoint at %.2f m/s, faster than %s's %.2f m/s: the drone "
                  "lags its shot (t = %.1f s)\n", d.name.c_str(), d.request.c_str(), out.viewpoint_speed, d.name.c_str(),
                  d.settings.max_speed, t_);
      d.warned_outpaced = true;
    }
  } else {
    d.outpaced_since = -1;
  }
  const bool held = (out.safety_flags & DC_SAFETY_FRAMING_HELD) != 0;
  if (held && !d.framing_held)
    std::printf("  warning    %s at t = %.2f s: the two framed targets coincide; keeping the last viewpoint until they separate\n",
                d.name.c_str(), t_);
  d.framing_held = held;
  if (out.replanned) {
    const dc_vec3* pts = nullptr;
    int32_t count = 0;
    ctx_.check(dc_drone_get_path(ctx_.get(), d.id, &pts, &count), "dc_drone_get_path");
    d.paths.emplace_back(pts, pts + count);
    if (d.paths.size() > kDrawnPlans && !d.samples.keeps_history()) d.paths.erase(d.paths.begin());
    std::vector<dc_vec3> curve(300);
    int32_t written = 0;
    ctx_.check(dc_drone_sample_trajectory(ctx_.get(), d.id, 300, curve.data(), &written), "dc_drone_sample_trajectory");
    curve.resize(written);
    d.curves.push_back(curve);
    if (d.curves.size() > kDrawnPlans && !d.samples.keeps_history()) d.curves.erase(d.curves.begin());
    d.curve = curve;
  }
  // A dodging drone flies to its dodge point, off the curve on purpose (Director::follow): no
  // tracking error then (the distance to the curve is the dodge's, up to 0.64 m in the default
  // scenario with anticipation on; the distance to the dodge point, metres while it flies there).
  if (!d.curve.empty() && out.mode != DC_MODE_IDLE && !(out.safety_flags & DC_SAFETY_DODGING))
    s.tracking_error = polyline_distance(s.state.position, d.curve);
  ctx_.check(dc_scene_clearance(ctx_.get(), s.state.position, &s.clearance, nullptr), "dc_scene_clearance");
  if (out.framed_count > 0) {
    // Wanted sizes and view angles are those of the requested viewpoint; screen positions
    // are the requested ones. The actual pose is evaluated against them.
    dc_camera cam = dc_default_camera();
    cam.fov_h = d.settings.fov_h;
    cam.aspect = d.settings.aspect;
    std::vector<dc_framed_target> tg(out.framed_count);
    std::vector<dc_framing_spec> spec(out.framed_count);
    for (int k = 0; k < out.framed_count; ++k) {
      for (const auto& t : targets_)
        if (t.id.index == out.framed[k].index && t.id.generation == out.framed[k].generation) {
          const Eigen::Vector3d p = t.track.position(t_);
          tg[k] = {v3(p), 0.15, t.yaw};
        }
      spec[k] = {out.framed_screen[k], 0.1, 0, 0};
    }
    // The asked view angle, not the roll-aware viewpoint the director moved to: the view
    // angle given up for the screen positions shows in the view-angle metric.
    dc_drone_pose want{out.asked_viewpoint, 0, 0, out.goal_yaw, out.goal_tilt};
    std::vector<dc_framing_target_metrics> per(out.framed_count);
    dc_framing_metrics m{};
    if (dc_framing_evaluate(ctx_.get(), &cam, &want, tg.data(), spec.data(), out.framed_count, &m, per.data()) == DC_OK) {
      for (int k = 0; k < out.framed_count; ++k) {
        spec[k].screen_size = std::max(per[k].screen_size, 1e-3);
        spec[k].view_azimuth = per[k].view_azimuth;
        spec[k].view_elevation = std::clamp(per[k].view_elevation, -M_PI / 2, M_PI / 2);
      }
      dc_drone_pose actual{s.state.position, 0, 0, s.state.yaw, s.gimbal_tilt};
      if (dc_framing_evaluate(ctx_.get(), &cam, &actual, tg.data(), spec.data(), out.framed_count, &s.framing, per.data()) == DC_OK) {
        s.framed = 1;
        for (int k = 0; k < out.framed_count; ++k) s.targets_visible += per[k].on_screen && per[k].unoccluded == 1;
      }
    }
    dc_last_error(ctx_.get());  // a target at the eye is not worth failing the run for
  }
  d.samples.add(s);
  d.held.add(s);
}

ShotCamera ScenarioRun::camera_of(int i, int width, int height) const {
  const RunDrone& d = drones_[i];
  ShotCamera cam;
  cam.position = d.state.position;
  // The rendered camera is gimbal-stabilised: body roll and pitch are not shown.
  cam.yaw = d.state.yaw;
  cam.tilt = d.gimbal_tilt;
  cam.fov_deg = d.settings.fov_h / kDeg;
  cam.width = width;
  cam.height = height;
  return cam;
}

std::vector<dc_obstacle_desc> ScenarioRun::obstacles_at(double t) const {
  std::vector<dc_obstacle_desc> out;
  for (const auto& [id, o] : obstacles_) {
    out.push_back(o.shape);
    out.back().centre = o.centre(t);
  }
  return out;
}

std::vector<Prop> ScenarioRun::props_for(int i) const {
  std::vector<Prop> props;
  for (size_t k = 0; k < targets_.size(); ++k) {
    Prop p;
    p.kind = Prop::Person;
    p.head = v3(targets_[k].track.position(t_));
    p.floor_z = floor_z_;
    p.colour = actor_colour(static_cast<int>(k));
    props.push_back(p);
  }
  for (size_t k = 0; k < drones_.size(); ++k) {
    if (static_cast<int>(k) == i) continue;
    Prop p;
    p.kind = Prop::Drone;
    p.head = drones_[k].state.position;
    p.colour = {30, 30, 30};
    props.push_back(p);
  }
  return props;
}

}  // namespace host
