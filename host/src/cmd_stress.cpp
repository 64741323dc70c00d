// `dronecine-host stress`: randomized safety episodes on the shipped studio. Each episode has
// 1-4 drones, two actors on random waypoint paths (walks, runs, sudden turns), 1-3 obstacles
// crossing at random times, headings and speeds up to the drones' maximum speed, random
// framings and master switches. It prints and writes per-episode minimum clearances and
// violations (docs/safety.md); episodes whose every contact had no escape at all (the
// "unfleeable" rule below) are counted separately and named. Exit status 3 when a drone was
// inside its radius in any other episode.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <mutex>
#include <random>
#include <thread>

#include "run_loop.hpp"
#include "safety_report.hpp"

namespace host {
namespace {

namespace fs = std::filesystem;

struct StressOptions {
  int episodes = 30;
  int seed = 1;
  double duration = 8.0;
  std::string output = "stress.json";
  std::string samples = "samples";
  int only = -1;  // >= 0: run just this episode and write its scenario next to the output
  bool trace = false;  // with `only`: every tick of every drone as CSV next to the output
  int jobs = 1;  // episodes run at once, each on its own thread and Context
};

struct Rng {
  std::mt19937 g;
  explicit Rng(uint32_t seed) : g(seed) {}
  double uni(double a, double b) { return std::uniform_real_distribution<double>(a, b)(g); }
  int pick(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(g); }
};

// m, horizontal distance of a drone's start from an actor's: the drones' safety distance.
constexpr double kActorStartClearance = 1.2;
// Studio floor area the actors and drones use (the room is 14 x 12 m with a stage).
constexpr double kXLo = 1.5, kXHi = 12.5, kYLo = 1.5, kYHi = 10.5;

nlohmann::json actor_path(Rng& r, double duration) {
  nlohmann::json wps = nlohmann::json::array();
  double x = r.uni(4, 10), y = r.uni(4, 8), t = 0;
  wps.push_back({{"p", {x, y, 1.6}}, {"t", 0.0}});
  while (t < duration) {
    // Walks (0.5-1.4 m/s) and runs (up to 3 m/s); each waypoint is a sudden turn.
    const double speed = r.uni(0, 1) < 0.3 ? r.uni(2.0, 3.0) : r.uni(0.5, 1.4);
    const double len = r.uni(1.0, 4.0), heading = r.uni(-M_PI, M_PI);
    x = std::clamp(x + len * std::cos(heading), 3.0, 11.0);
    y = std::clamp(y + len * std::sin(heading), 3.5, 9.0);
    t += std::max(0.3, len / speed);
    wps.push_back({{"p", {x, y, 1.6}}, {"t", t}});
  }
  return {{"waypoints", wps}};
}

// An obstacle that waits out of the room, then crosses through `through` at `speed`.
nlohmann::json crossing(Rng& r, const dc_vec3& through, double speed, double t_cross) {
  const double heading = r.uni(-M_PI, M_PI), run_in = 7.0;
  const double cx = std::cos(heading), cy = std::sin(heading);
  const double z = r.uni(0.6, 1.6);
  const dc_vec3 a{through.x - cx * run_in, through.y - cy * run_in, z}, b{through.x + cx * run_in, through.y + cy * run_in, z};
  const double t0 = std::max(0.0, t_cross - run_in / speed);
  nlohmann::json o;
  const int kind = r.pick(0, 2);
  if (kind == 0) o = {{"shape", "sphere"}, {"radius", r.uni(0.2, 0.5)}};
  if (kind == 1) o = {{"shape", "capsule"}, {"radius", r.uni(0.2, 0.4)}, {"half_height", r.uni(0.3, 0.7)}};
  if (kind == 2) o = {{"shape", "box"}, {"half_extents", {r.uni(0.2, 0.5), r.uni(0.2, 0.5), r.uni(0.2, 0.6)}}, {"yaw_deg", heading * 180 / 3.14159265358979323846}};
  o["waypoints"] = {{{"p", {a.x, a.y, a.z}}, {"t", 0.0}}, {{"p", {a.x, a.y, a.z}}, {"t", t0 + 1e-3}},
                    {{"p", {b.x, b.y, b.z}}, {"speed", speed}}};
  return o;
}

// ---- The "unfleeable" rule (docs/safety.md) -------------------------------------------
// A contact counts apart only when no escape existed: from the drone's recorded state at the
// moment the hazard's current straight-line motion began (its last start or sudden turn, when
// a constant-velocity prediction first showed where it was going), no full-thrust flight in
// any of kFleeDirections constant directions keeps it outside its radius of every moving
// hazard's actual motion (the one it touched and all the others: a flight out of one actor's
// way into the other's is no escape) until kFleeAfter seconds past the contact. The escape flies the simulator's
// airframe (its attitude lag from the recorded attitude, full tilt, drag, vertical speed) and
// is generous to the drone (no walls but floor and ceiling, no speed cap, the full tilt where
// the filter counts on brake_fraction of it), so an episode counted apart had no way out.
constexpr int kFleeDirections = 32;
constexpr double kFleeAfter = 0.5;      // s past the contact the escape must still hold
constexpr double kFleeStep = 1.0 / 120;  // s, integration step of the escape
constexpr double kTurn = 0.05;           // m/s: a velocity change above this is a new motion
constexpr double kGravity = 9.80665;

double shape_gap(const dc_obstacle_desc& o, const dc_vec3& at) {
  const double dx = at.x - o.centre.x, dy = at.y - o.centre.y, dz = at.z - o.centre.z;
  switch (o.kind) {
    case DC_SHAPE_SPHERE: return std::sqrt(dx * dx + dy * dy + dz * dz) - o.radius;
    case DC_SHAPE_CAPSULE: {
      const double z = dz - std::clamp(dz, -o.half_height, o.half_height);
      return std::sqrt(dx * dx + dy * dy + z * z) - o.radius;
    }
    default: {
      const double c = std::cos(o.yaw), sn = std::sin(o.yaw);
      const double q[3] = {std::abs(c * dx + sn * dy) - o.half_extents.x, std::abs(-sn * dx + c * dy) - o.half_extents.y,
                           std::abs(dz) - o.half_extents.z};
      double out = 0, in = std::max({q[0], q[1], q[2]});
      for (double v : q) out += std::max(v, 0.0) * std::max(v, 0.0);
      return std::sqrt(out) + std::min(in, 0.0);
    }
  }
}

// One moving hazard as the scenario scripted it: gap from a point at time t, and its velocity.
struct MovingHazard {
  std::function<double(const dc_vec3&, double)> gap;
  std::function<dc_vec3(double)> velocity;
};

std::vector<std::pair<int, MovingHazard>> moving_hazards(const ScenarioRun& run, double target_radius) {
  std::vector<std::pair<int, MovingHazard>> out;
  const double floor_z = run.doc()["scene"].value("floor_z", 0.0);
  for (const auto& tg : run.targets()) {
    const auto* track = &tg.track;
    out.push_back({DC_HAZARD_TARGET,
                   {[track, floor_z, target_radius](const dc_vec3& p, double t) {
                      const auto h = track->position(t);
                      const double z = std::clamp(p.z, std::min(floor_z, h.z()), h.z());
                      return std::sqrt((p.x - h.x()) * (p.x - h.x()) + (p.y - h.y()) * (p.y - h.y()) + (p.z - z) * (p.z - z)) - target_radius;
                    },
                    [track](double t) {
                      const auto v = track->velocity(t);
                      return dc_vec3{v.x(), v.y(), v.z()};
                    }}});
  }
  const size_t n = run.obstacles_at(0).size();
  for (size_t k = 0; k < n; ++k)
    out.push_back({DC_HAZARD_OBSTACLE,
                   {[&run, k](const dc_vec3& p, double t) { return shape_gap(run.obstacles_at(t)[k], p); },
                    [&run, k](double t) {
                      const double h = 1e-3;
                      const auto a = run.obstacles_at(std::max(0.0, t - h))[k].centre, b = run.obstacles_at(t + h)[k].centre;
                      const double span = t + h - std::max(0.0, t - h);
                      return dc_vec3{(b.x - a.x) / span, (b.y - a.y) / span, (b.z - a.z) / span};
                    }}});
  return out;
}

// Whether some full-thrust escape from the drone's state at t_start keeps it outside `radius`
// of every hazard in hs until t_end.
bool escape_exists(const RunDrone& d, const Sample& from, const std::vector<const MovingHazard*>& hs, double t_end,
                   double floor_z, double ceiling_z) {
  const auto& P = d.quad->params();
  const double r = d.settings.radius, yaw = from.state.yaw;
  const double lag = 1 - std::exp(-kFleeStep / P.attitude_time_constant);
  for (int k = 0; k < kFleeDirections; ++k)
    for (int vert = -1; vert <= 1; ++vert) {
      const double ang = 2 * M_PI * k / kFleeDirections;
      dc_vec3 p = from.state.position, v = from.state.velocity;
      // World-frame tilt (rad, x and y), from the recorded attitude, turning towards full tilt
      // along the escape with the autopilot's time constant.
      double tx = from.state.roll * std::cos(yaw) + from.state.pitch * std::sin(yaw);
      double ty = from.state.roll * std::sin(yaw) - from.state.pitch * std::cos(yaw);
      bool clear = true;
      for (double t = from.t; t <= t_end && clear; t += kFleeStep) {
        tx += (P.max_tilt * std::cos(ang) - tx) * lag;
        ty += (P.max_tilt * std::sin(ang) - ty) * lag;
        v.x += (kGravity * std::tan(tx) - P.drag * v.x) * kFleeStep;
        v.y += (kGravity * std::tan(ty) - P.drag * v.y) * kFleeStep;
        v.z += (vert * P.max_vertical_speed - v.z) * (1 - std::exp(-kFleeStep / P.vertical_time_constant));
        p.x += v.x * kFleeStep, p.y += v.y * kFleeStep;
        p.z = std::clamp(p.z + v.z * kFleeStep, floor_z + r, ceiling_z - r);
        for (const MovingHazard* h : hs) clear = clear && h->gap(p, t + kFleeStep) >= r;
      }
      if (clear) return true;
    }
  return false;
}

// Every entry of drone d into contact with a moving hazard that had no escape, as JSON
// (empty: every contact of d was avoidable, or d had none). `avoidable` counts the others.
nlohmann::json unfleeable_contacts(const ScenarioRun& run, const RunDrone& d, double target_radius, int& avoidable) {
  nlohmann::json out = nlohmann::json::array();
  const auto& S = d.samples.history();
  const auto hazards = moving_hazards(run, target_radius);
  const double floor_z = run.doc()["scene"].value("floor_z", 0.0), ceiling_z = run.doc()["scene"].value("ceiling_z", 4.0);
  bool inside = false;
  for (size_t i = 0; i < S.size(); ++i) {
    int kind = -1;
    for (int k = 0; k < DC_HAZARD_KIND_COUNT; ++k)
      if (S[i].out.clearance[k] < d.settings.radius && (kind < 0 || S[i].out.clearance[k] < S[i].out.clearance[kind])) kind = k;
    const bool entered = kind >= 0 && !inside;
    inside = kind >= 0;
    if (!entered) continue;
    // The moving hazard of that kind nearest to the drone now.
    const MovingHazard* h = nullptr;
    double best = INFINITY;
    for (const auto& [hk, mh] : hazards)
      if (hk == kind) {
        const double g = mh.gap(S[i].state.position, S[i].t);
        if (g < best) best = g, h = &mh;
      }
    size_t s = i;
    if (h) {
      const auto vc = h->velocity(S[i].t);
      while (s > 0) {
        const auto vp = h->velocity(S[s - 1].t);
        if (std::hypot(vp.x - vc.x, vp.y - vc.y, vp.z - vc.z) > kTurn) break;
        --s;
      }
    }
    std::vector<const MovingHazard*> all;
    for (const auto& [hk, mh] : hazards) all.push_back(&mh);
    if (h && !escape_exists(d, S[s], all, S[i].t + kFleeAfter, floor_z, ceiling_z)) {
      // Whether the rule of 2026-12-18, which checked the escape against the touched hazard
      // alone, would have found one: reported, so a reclassification is visible.
      const bool alone = escape_exists(d, S[s], {h}, S[i].t + kFleeAfter, floor_z, ceiling_z);
      out.push_back({{"t", S[i].t}, {"kind", hazard_name(kind)}, {"motion_began_t", S[s].t},
                     {"escape_from_it_alone", alone}});
    } else {
      ++avoidable;
    }
  }
  return out;
}

// The first tick a drone is inside its radius, and what it was doing in the second before:
// the classification docs/safety.md tabulates (hazard kind, phase, whether the filter acted).
nlohmann::json first_contact(const RunDrone& d) {
  const auto& S = d.samples.history();
  for (size_t i = 0; i < S.size(); ++i) {
    int kind = -1;
    for (int k = 0; k < DC_HAZARD_KIND_COUNT; ++k)
      if (S[i].out.clearance[k] < d.settings.radius && (kind < 0 || S[i].out.clearance[k] < S[i].out.clearance[kind])) kind = k;
    if (kind < 0) continue;
    int filtered = 0, dodging = 0, escaping = 0, master_change = 0;
    const size_t from = i >= 30 ? i - 30 : 0;
    for (size_t j = from; j <= i; ++j) {
      filtered += (S[j].out.safety_flags & DC_SAFETY_FILTERED) != 0;
      dodging += (S[j].out.safety_flags & DC_SAFETY_DODGING) != 0;
      escaping += (S[j].out.safety_flags & DC_SAFETY_ESCAPING) != 0;
      master_change += j > from && S[j].out.role != S[j - 1].out.role;
    }
    const auto& v = S[i].state.velocity;
    return {{"drone", d.name}, {"t", S[i].t}, {"kind", hazard_name(kind)}, {"mode", S[i].out.mode}, {"role", S[i].out.role},
            {"filtered_1s", filtered}, {"dodging_1s", dodging}, {"escaping_1s", escaping}, {"role_changes_1s", master_change},
            {"speed", std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z)}, {"clearance", S[i].out.clearance[kind]},
            {"clearance_1s_before", S[from].out.clearance[kind]}, {"threat_kind_1s_before", S[from].out.threat_kind}};
  }
  return nullptr;
}

// Every tick of every drone (state with attitude, command, safety flags, clearance per kind):
// what a contact is diagnosed from (docs/safety.md).
void write_trace(const ScenarioRun& run, const std::string& path) {
  std::ofstream f(path);
  if (!f) throw HostError("cannot write '" + path + "'");
  f << "t,drone,x,y,z,vx,vy,vz,roll,pitch,yaw,cmd_roll,cmd_pitch,cmd_vz,goal_x,goal_y,goal_z,mode,role,flags,threat_kind,threat_time";
  for (int k = 0; k < DC_HAZARD_KIND_COUNT; ++k) f << ",clear_" << hazard_name(k);
  f << "\n";
  char buf[64];
  const auto num = [&](double v) {
    std::snprintf(buf, sizeof buf, "%.4f", v);
    return std::string(buf);
  };
  for (const auto& d : run.drones())
    for (const Sample& s : d.samples.history()) {
      const auto& st = s.state;
      const auto& o = s.out;
      f << num(s.t) << "," << d.name << "," << num(st.position.x) << "," << num(st.position.y) << "," << num(st.position.z)
        << "," << num(st.velocity.x) << "," << num(st.velocity.y) << "," << num(st.velocity.z) << "," << num(st.roll) << ","
        << num(st.pitch) << "," << num(st.yaw) << "," << num(o.command.roll) << "," << num(o.command.pitch) << ","
        << num(o.command.vertical_speed) << "," << num(o.goal.x) << "," << num(o.goal.y) << "," << num(o.goal.z) << ","
        << o.mode << "," << o.role << "," << o.safety_flags << "," << o.threat_kind << "," << num(o.threat_time);
      for (int k = 0; k < DC_HAZARD_KIND_COUNT; ++k) f << "," << num(std::min(o.clearance[k], 99.0));
      f << "\n";
    }
}

struct Episode {
  nlohmann::json doc;
  double fastest_obstacle = 0, slowest_drone = 1e9;
};

Episode make_episode(const Context& probe, Rng& r, const StressOptions& opt, const std::string& scene, const std::string& cache) {
  Episode e;
  auto& d = e.doc;
  d["name"] = "stress";
  d["seed"] = r.pick(1, 1 << 20);
  d["scene"] = {{"file", scene}, {"floor_z", 0.0}, {"ceiling_z", 4.0}};
  d["roadmap"] = {{"seed", 1}, {"drone_radius", 0.35}, {"cache", cache}};
  d["duration"] = opt.duration;
  d["dt"] = 1.0 / 30;
  d["framings"] = opt.samples + "/framings.json";
  d["targets"] = {actor_path(r, opt.duration), actor_path(r, opt.duration)};
  d["targets"][0]["name"] = "A";
  d["targets"][1]["name"] = "B";
  const int n = r.pick(1, 4);
  std::vector<dc_vec3> starts;
  for (int tries = 0; static_cast<int>(starts.size()) < n && tries < 2000; ++tries) {
    const dc_vec3 p{r.uni(kXLo, kXHi), r.uni(kYLo, kYHi), r.uni(1.2, 2.6)};
    double c = 0;
    probe.check(dc_scene_clearance(probe.get(), p, &c, nullptr), "dc_scene_clearance");
    bool apart = c > 0.9;
    for (const auto& q : starts) apart &= std::hypot(p.x - q.x, p.y - q.y) > 1.8;
    // Not inside an actor's safety distance at take-off: a drone placed in contact with a
    // person has no command that avoids it (most contacts of the first 1000-episode run,
    // docs/safety.md). The actors still walk and run into drones after t = 0.
    for (const auto& a : d["targets"]) {
      const auto& w = a["waypoints"][0]["p"];
      apart &= std::hypot(p.x - w[0].get<double>(), p.y - w[1].get<double>()) > kActorStartClearance;
    }
    if (apart) starts.push_back(p);
  }
  d["drones"] = nlohmann::json::array();
  for (size_t i = 0; i < starts.size(); ++i) {
    const double vmax = r.uni(1.2, 2.5);
    e.slowest_drone = std::min(e.slowest_drone, vmax);
    d["drones"].push_back({{"name", "d" + std::to_string(i)}, {"role", i == 0 ? "master" : "slave"},
                           {"start", {starts[i].x, starts[i].y, starts[i].z}}, {"yaw_deg", r.uni(-180, 180)},
                           {"tilt_deg", {-30, 10}}, {"max_speed", vmax}, {"max_acceleration", 1.0}, {"safety_distance", 1.2}});
  }
  nlohmann::json timeline = nlohmann::json::array();
  for (double t = 0; t < opt.duration - 1; t += r.uni(2.0, 5.0))
    timeline.push_back({{"t", t}, {"drone", "d0"},
                        {"framing", {{"targets", {"A", "B"}}, {"phi", r.uni(-0.2, 0.5)}, {"theta", r.uni(-0.9, 0.9)}}}});
  if (starts.size() > 1)
    for (double t = r.uni(2, 6); t < opt.duration - 1; t += r.uni(3, 6))
      timeline.push_back({{"t", t}, {"make_master", "d" + std::to_string(r.pick(0, static_cast<int>(starts.size()) - 1))}});
  d["timeline"] = timeline;
  d["obstacles"] = nlohmann::json::array();
  const int m = r.pick(1, 3);
  for (int k = 0; k < m; ++k) {
    const dc_vec3 aim = starts[r.pick(0, static_cast<int>(starts.size()) - 1)];
    const dc_vec3 through{aim.x + r.uni(-1, 1), aim.y + r.uni(-1, 1), aim.z};
    const double speed = r.uni(0.3, 1.0) * e.slowest_drone;
    e.fastest_obstacle = std::max(e.fastest_obstacle, speed);
    // The obstacle waits 7 m off its crossing point; where that is at a drone's start the
    // scenario is refused (a drone may not start inside an obstacle), so draw it again.
    nlohmann::json o;
    for (int tries = 0; tries < 50; ++tries) {
      o = crossing(r, through, speed, r.uni(1.0, opt.duration - 2));
      const auto& w = o["waypoints"][0]["p"];
      bool clear = true;
      for (const auto& q : starts) clear &= std::hypot(w[0].get<double>() - q.x, w[1].get<double>() - q.y) > 2.0;
      if (clear) break;
    }
    d["obstacles"].push_back(o);
  }
  return e;
}

// One episode's outcome: its JSON entry, its console line and what the summary counts.
struct Outcome {
  nlohmann::json entry;
  std::string line;
  bool failed = false, contact = false, apart = false, joint_only = false, margin = false;
  double ep_min = INFINITY;
};

// Runs one generated episode on its own Context (episodes share nothing but the roadmap
// cache file, which exists before workers start, so they only read it).
Outcome run_episode(int i, const Episode& e, const Scenario& probe_sc, const StressOptions& opt) {
  Outcome o;
  Scenario sc = probe_sc;
  sc.doc = e.doc;
  Context ctx;
  std::optional<ScenarioRun> run_slot;
  try {
    run_slot.emplace(ctx, sc, true);
    for (auto& d : run_slot->drones()) d.samples.keep_history();  // contacts are classified from every tick
    while (!run_slot->finished()) run_slot->tick();
  } catch (const HostError& err) {
    // An episode the library refused mid-run (e.g. both framed actors at one point: their
    // random paths are clamped to the same corner) is named and counted, and the rest still
    // run: a 1000-episode measurement is not lost to one episode.
    o.failed = true;
    o.line = "episode " + std::to_string(i) + ": FAILED: " + err.what();
    o.entry = {{"episode", i}, {"failed", err.what()}};
    return o;
  }
  ScenarioRun& run = *run_slot;
  if (opt.only >= 0 && opt.trace) write_trace(run, opt.output + ".trace.csv");
  dc_safety_settings ss = dc_default_safety_settings();
  ctx.check(dc_safety_get(ctx.get(), &ss), "dc_safety_get");
  double ep_min = INFINITY;
  int ep_contact = 0, ep_margin = 0, avoidable = 0, unfleeable = 0;
  nlohmann::json per = nlohmann::json::array();
  for (const auto& d : run.drones()) {
    const SafetyTally t = tally_safety(d);
    ep_min = std::min(ep_min, t.min_clearance() - t.radius);
    ep_contact += t.contact_ticks();
    for (const auto& k : t.kind) ep_margin = std::max(ep_margin, k.under_margin);
    per.push_back({{"name", d.name}, {"safety", safety_json(t)}});
    if (t.contact_ticks() > 0) {
      per.back()["first_contact"] = first_contact(d);
      per.back()["unfleeable"] = unfleeable_contacts(run, d, ss.target_radius, avoidable);
      unfleeable += per.back()["unfleeable"].size();
    }
  }
  // Counted apart only when every contact of the episode had no escape (unfleeable_contacts).
  const bool apart = ep_contact > 0 && avoidable == 0 && unfleeable > 0;
  // Counted apart only because an escape from the touched hazard alone ran into another one.
  bool joint_only = false;
  for (const auto& pd : per)
    if (pd.contains("unfleeable"))
      for (const auto& u : pd["unfleeable"]) joint_only = joint_only || u.value("escape_from_it_alone", false);
  o.contact = ep_contact > 0;
  o.apart = apart;
  o.joint_only = apart && joint_only;
  o.margin = ep_margin > 0;
  o.ep_min = ep_min;
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "episode %4d: %zu drones, %zu obstacles (fastest %.2f m/s, slowest drone %.2f m/s)%s: min clearance beyond radius %+.3f m, %d contact ticks, %d ticks inside margin",
                i, run.drones().size(), e.doc["obstacles"].size(), e.fastest_obstacle, e.slowest_drone,
                apart ? " [unfleeable]" : "", ep_min, ep_contact, ep_margin);
  o.line = buf;
  o.entry = {{"episode", i}, {"drones", run.drones().size()}, {"obstacles", e.doc["obstacles"].size()},
             {"fastest_obstacle_mps", e.fastest_obstacle}, {"slowest_drone_mps", e.slowest_drone},
             {"unfleeable", apart}, {"min_clearance_beyond_radius_m", ep_min},
             {"contact_ticks", ep_contact}, {"ticks_inside_margin", ep_margin}, {"per_drone", per}};
  return o;
}

int stress(StressOptions opt) {
  opt.samples = fs::absolute(opt.samples).lexically_normal().string();
  const std::string scene = opt.samples + "/scenes/studio.obj";
  const fs::path cache_dir = fs::temp_directory_path() / "dronecine_stress";
  fs::create_directories(cache_dir);
  const std::string cache = (cache_dir / "studio.dcrm").string();
  Scenario probe_sc;
  probe_sc.path = opt.samples + "/scenarios/stress";
  probe_sc.directory = opt.samples + "/scenarios";
  probe_sc.doc = {{"scene", {{"file", scene}, {"floor_z", 0.0}, {"ceiling_z", 4.0}}}};
  Context probe;
  load_scenario_scene(probe, probe_sc);
  std::ofstream out(opt.output);
  if (!out) throw HostError("cannot write '" + opt.output + "'");
  const auto t0 = std::chrono::steady_clock::now();
  const int first = opt.only >= 0 ? opt.only : 0, last = opt.only >= 0 ? opt.only + 1 : opt.episodes;
  // Episodes are generated here, in order, from their own seeds (the probe context is not
  // shared with the workers), so the set does not depend on --jobs.
  std::vector<Episode> eps;
  for (int i = first; i < last; ++i) {
    Rng r(static_cast<uint32_t>(opt.seed) * 7919u + static_cast<uint32_t>(i));
    eps.push_back(make_episode(probe, r, opt, scene, cache));
    if (opt.only >= 0) std::ofstream(opt.output + ".scenario.json") << eps.back().doc.dump(1) << "\n";
  }
  const int n = last - first;
  std::vector<Outcome> res(n);
  std::mutex print_mutex;
  const auto report = [&](int k) {
    const std::lock_guard<std::mutex> lock(print_mutex);
    std::printf("%s\n", res[k].line.c_str());
    std::fflush(stdout);
  };
  const auto run_one = [&](int k) {
    try {
      res[k] = run_episode(first + k, eps[k], probe_sc, opt);
    } catch (const std::exception& err) {
      // An exception may not leave a worker thread (std::terminate): the episode is failed.
      res[k].failed = true;
      res[k].line = "episode " + std::to_string(first + k) + ": FAILED: " + err.what();
      res[k].entry = {{"episode", first + k}, {"failed", err.what()}};
    }
    report(k);
  };
  int k0 = 0;
  // Without a roadmap cache the first episode builds and writes it: alone, so two workers
  // never write the same file.
  const int jobs = std::clamp(opt.jobs, 1, std::max(1, n));
  if (jobs > 1 && !fs::exists(cache) && n > 0) {
    run_one(0);
    k0 = 1;
  }
  std::atomic<int> next{k0};
  const auto work = [&] {
    for (int k; (k = next.fetch_add(1)) < n;) {
      run_one(k);
    }
  };
  std::vector<std::thread> pool;
  for (int j = 1; j < jobs; ++j) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();

  nlohmann::json episodes = nlohmann::json::array();
  int contact = 0, contact_unfleeable = 0, margin_eps = 0;
  double worst = INFINITY;
  std::vector<int> named, named_unfleeable, named_joint_only, failed;
  for (int k = 0; k < n; ++k) {
    const Outcome& o = res[k];
    const int i = first + k;
    episodes.push_back(o.entry);
    if (o.failed) {
      failed.push_back(i);
      continue;
    }
    if (o.joint_only) named_joint_only.push_back(i);
    (o.apart ? contact_unfleeable : contact) += o.contact;
    if (o.contact) (o.apart ? named_unfleeable : named).push_back(i);
    margin_eps += o.margin;
    worst = std::min(worst, o.ep_min);
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const int ran = static_cast<int>(episodes.size());
  const nlohmann::json summary = {{"episodes", ran}, {"seed", opt.seed}, {"duration_s", opt.duration},
                                  {"episodes_with_contact", contact}, {"unfleeable_contact_episodes", contact_unfleeable},
                                  {"episodes_inside_margin", margin_eps}, {"min_clearance_beyond_radius_m", worst},
                                  {"contact_episodes", named}, {"unfleeable_episodes", named_unfleeable},
                                  {"unfleeable_only_counting_every_hazard", named_joint_only}, {"failed_episodes", failed},
                                  {"jobs", jobs}, {"seconds", secs}};
  out << nlohmann::json{{"summary", summary}, {"episodes", episodes}}.dump(1) << "\n";
  std::printf("stress: %d episodes (seed %d, %d jobs) in %.0f s: %d with a drone inside its radius, %d inside radius + margin, "
              "min clearance beyond radius %+.3f m; %d more with only unfleeable contacts\n",
              ran, opt.seed, jobs, secs, contact, margin_eps, worst, contact_unfleeable);
  for (int i : named) std::printf("  contact in episode %d\n", i);
  for (int i : named_unfleeable)
    std::printf("  unfleeable contact in episode %d%s\n", i,
                std::find(named_joint_only.begin(), named_joint_only.end(), i) != named_joint_only.end()
                    ? " (an escape from the touched hazard alone existed: it ran into another)"
                    : "");
  for (int i : failed) std::printf("  episode %d failed (the message above)\n", i);
  std::printf("wrote %s\n", opt.output.c_str());
  if (contact > 0) return kExitContact;
  return failed.empty() ? 0 : 1;
}

const Register reg{{"stress", "Randomized safety episodes: moving obstacles, actors, 1-4 drones; per-episode clearances",
                    [](CLI::App& app) {
                      auto o = std::make_shared<StressOptions>();
                      app.add_option("--episodes", o->episodes, "episodes to run")->capture_default_str()->check(CLI::Range(1, 1000000));
                      app.add_option("--seed", o->seed, "seed of the episode generator")->capture_default_str();
                      app.add_option("--duration", o->duration, "seconds per episode")->capture_default_str()->check(CLI::Range(2.0, 120.0));
                      app.add_option("-o,--output", o->output, "per-episode JSON file")->capture_default_str();
                      app.add_option("--episode", o->only, "run only this episode (named in a report) and write its scenario to OUTPUT.scenario.json");
                      app.add_flag("--trace", o->trace, "with --episode: write every tick of every drone to OUTPUT.trace.csv");
                      app.add_option("-j,--jobs", o->jobs, "episodes run at once (threads; results do not depend on it)")->capture_default_str()->check(CLI::Range(1, 256));
                      app.add_option("--samples", o->samples, "the samples folder (scenes, framings)")->capture_default_str();
                      return [o] { return stress(*o); };
                    }}};

}  // namespace
}  // namespace host
