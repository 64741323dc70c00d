#include "scenario_keys.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cctype>

#include "command.hpp"

namespace host {

using nlohmann::json;
using T = KeyType;

// Every key a scenario file may hold. One row per key; a row's parent must be a row of type
// Object (parent.key) or ObjectList (parent[].key). Ranges are inclusive unless lo_open.
// Angles in user files are degrees and their key ends in _deg.
const std::vector<KeySpec>& scenario_keys() {
  static const std::vector<KeySpec> keys = {
      {.path = "name", .type = T::String, .doc = "shown in the summary and the report", .def = "the file name"},
      {.path = "seed", .type = T::Integer, .doc = "simulator seed (wind gusts); same seed, same trajectory hash", .def = "1", .lo = 0},
      {.path = "duration", .type = T::Number, .doc = "simulated seconds", .def = "20", .lo = 0, .hi = 3600, .lo_open = true},
      {.path = "dt", .type = T::Number, .doc = "command period, s (the AR.Drone's 1/30 s)", .def = "0.0333", .lo = 0, .hi = 0.2, .lo_open = true},
      {.path = "wind_gusts", .type = T::Number, .doc = "standard deviation of the simulated gust acceleration, m/s^2", .def = "0", .lo = 0, .hi = 10},
      {.path = "framings", .type = T::String, .doc = "framing library file (../framings.json); slaves are coordinated around the master with it"},
      {.path = "shot_width", .type = T::Integer, .doc = "shot width, pixels", .def = "640", .lo = 16, .hi = 8192},
      {.path = "shot_height", .type = T::Integer, .doc = "shot height, pixels", .def = "360", .lo = 16, .hi = 8192},

      {.path = "scene", .type = T::Object, .doc = "the static scene", .required = true},
      {.path = "scene.file", .type = T::String, .doc = "any assimp format, relative to the scenario file", .required = true},
      {.path = "scene.up_axis", .type = T::String, .doc = "the asset's up axis", .def = "y for .gltf/.glb/.fbx, else z", .choices = "y|z"},
      {.path = "scene.scale", .type = T::Number, .doc = "asset units to metres", .def = "1", .lo = 0, .hi = 1e4, .lo_open = true},
      {.path = "scene.floor_z", .type = T::Number, .doc = "floor height, m", .def = "bottom of the mesh", .lo = -1e5, .hi = 1e5},
      {.path = "scene.ceiling_z", .type = T::Number, .doc = "ceiling height, m", .def = "top of the mesh", .lo = -1e5, .hi = 1e5},
      {.path = "scene.bounds_margin", .type = T::Number, .doc = "metres added to the flight volume in x and y", .def = "0", .lo = 0, .hi = 1e3},

      {.path = "roadmap", .type = T::Object, .doc = "sphere roadmap settings"},
      {.path = "roadmap.seed", .type = T::Integer, .doc = "sampling seed", .def = "1", .lo = 0},
      {.path = "roadmap.drone_radius", .type = T::Number, .doc = "m, spheres keep this clearance", .def = "0.35", .lo = 0, .hi = 5, .lo_open = true},
      {.path = "roadmap.max_sphere_radius", .type = T::Number, .doc = "m", .def = "2", .lo = 0, .hi = 100, .lo_open = true},
      {.path = "roadmap.coverage_samples", .type = T::Integer, .doc = "free-space samples that must be covered", .def = "300", .lo = 1, .hi = 1e6},
      {.path = "roadmap.cache", .type = T::String, .doc = "roadmap cache file", .def = "the scene file + .dcrm"},

      {.path = "targets", .type = T::ObjectList, .doc = "actors (the framed point is the head)"},
      {.path = "targets[].name", .type = T::String, .doc = "unique name", .def = "T<index>"},
      {.path = "targets[].waypoints", .type = T::ObjectList, .doc = "scripted path (or bvh)"},
      {.path = "targets[].waypoints[].p", .type = T::Vec3, .doc = "position, m", .lo = -1e5, .hi = 1e5, .required = true},
      {.path = "targets[].waypoints[].t", .type = T::Number, .doc = "time, s", .def = "from speed", .lo = 0, .hi = 1e6},
      {.path = "targets[].waypoints[].speed", .type = T::Number, .doc = "m/s from the previous waypoint", .def = "1", .lo = 0, .hi = 100, .lo_open = true},
      {.path = "targets[].loop", .type = T::Bool, .doc = "repeat the path or clip", .def = "false (waypoints), true (bvh)"},
      {.path = "targets[].bvh", .type = T::String, .doc = "motion capture clip (Y-up BVH)"},
      {.path = "targets[].joint", .type = T::String, .doc = "BVH joint followed", .def = "Head"},
      {.path = "targets[].offset", .type = T::Vec3, .doc = "m added to the BVH joint", .def = "[0, 0, 0]", .lo = -1e5, .hi = 1e5},
      {.path = "targets[].scale", .type = T::Number, .doc = "BVH units to metres", .def = "1", .lo = 0, .hi = 1e4, .lo_open = true},
      {.path = "targets[].yaw_deg", .type = T::Number, .doc = "initial facing, degrees", .def = "0", .lo = -3600, .hi = 3600},

      {.path = "obstacles", .type = T::ObjectList, .doc = "dynamic obstacles"},
      {.path = "obstacles[].shape", .type = T::String, .doc = "obstacle shape", .def = "sphere", .choices = "sphere|box|capsule"},
      {.path = "obstacles[].kind", .type = T::String, .doc = "old name", .renamed_to = "shape"},
      {.path = "obstacles[].radius", .type = T::Number, .doc = "m (sphere, capsule)", .def = "0.5", .lo = 0, .hi = 1e3, .lo_open = true},
      {.path = "obstacles[].half_extents", .type = T::Vec3, .doc = "m (box)", .def = "[0.5, 0.5, 0.5]", .lo = 0, .hi = 1e3},
      {.path = "obstacles[].half_height", .type = T::Number, .doc = "m (capsule)", .def = "0.5", .lo = 0, .hi = 1e3},
      {.path = "obstacles[].yaw_deg", .type = T::Number, .doc = "rotation about Z, degrees", .def = "0", .lo = -3600, .hi = 3600},
      {.path = "obstacles[].yaw", .type = T::Number, .doc = "old radians key", .renamed_to = "yaw_deg (degrees)"},
      {.path = "obstacles[].centre", .type = T::Vec3, .doc = "fixed position, m (or waypoints)", .lo = -1e5, .hi = 1e5},
      {.path = "obstacles[].waypoints", .type = T::ObjectList, .doc = "scripted path"},
      {.path = "obstacles[].waypoints[].p", .type = T::Vec3, .doc = "position, m", .lo = -1e5, .hi = 1e5, .required = true},
      {.path = "obstacles[].waypoints[].t", .type = T::Number, .doc = "time, s", .def = "from speed", .lo = 0, .hi = 1e6},
      {.path = "obstacles[].waypoints[].speed", .type = T::Number, .doc = "m/s from the previous waypoint", .def = "1", .lo = 0, .hi = 100, .lo_open = true},
      {.path = "obstacles[].loop", .type = T::Bool, .doc = "repeat the path", .def = "false"},

      {.path = "safety", .type = T::Object, .doc = "dc_safety_settings for every drone (docs/safety.md)"},
      {.path = "safety.margin", .type = T::Number, .doc = "m kept beyond each drone's radius", .def = "0.2", .lo = 0, .hi = 5},
      {.path = "safety.horizon", .type = T::Number, .doc = "s of constant-velocity prediction of moving hazards", .def = "2.5", .lo = 0.5, .hi = 30},
      {.path = "safety.brake_fraction", .type = T::Number, .doc = "of g tan(max tilt) the filter counts on to brake", .def = "0.7", .lo = 0, .hi = 1, .lo_open = true},
      {.path = "safety.target_radius", .type = T::Number, .doc = "m, an actor's body radius", .def = "0.3", .lo = 0, .hi = 2},
      {.path = "safety.filter", .type = T::Bool, .doc = "the last-line filter shapes every command", .def = "true"},

      {.path = "director", .type = T::Object, .doc = "dc_director_settings for the run (docs/director.md)"},
      {.path = "director.anticipation_horizon", .type = T::Number, .doc = "s: framing goals are planned for the targets predicted over the drone's time to arrive, at most this far ahead; 0 plans for where they are (run --anticipation overrides)", .def = "0", .lo = 0, .hi = 10},

      {.path = "drones", .type = T::ObjectList, .doc = "camera drones", .required = true},
      {.path = "drones[].name", .type = T::String, .doc = "unique name", .def = "drone<index>"},
      {.path = "drones[].role", .type = T::String, .doc = "exactly one master", .def = "master", .choices = "master|slave"},
      {.path = "drones[].start", .type = T::Vec3, .doc = "start position, m, inside the scene and clear of everything", .lo = -1e5, .hi = 1e5, .required = true},
      {.path = "drones[].yaw_deg", .type = T::Number, .doc = "start heading, degrees (0 looks along +Y)", .def = "0", .lo = -3600, .hi = 3600},
      {.path = "drones[].fov_deg", .type = T::Number, .doc = "horizontal field of view, degrees", .def = "90", .lo = 1, .hi = 179},
      {.path = "drones[].tilt_deg", .type = T::Range, .doc = "gimbal tilt interval [min, max], degrees; [0, 0] fixed camera", .def = "[0, 0]", .lo = -90, .hi = 90},
      {.path = "drones[].max_speed", .type = T::Number, .doc = "m/s", .def = "2", .lo = 0, .hi = 20, .lo_open = true},
      {.path = "drones[].max_acceleration", .type = T::Number, .doc = "m/s^2", .def = "1.5", .lo = 0, .hi = 20, .lo_open = true},
      {.path = "drones[].safety_distance", .type = T::Number, .doc = "m kept from every target", .def = "1", .lo = 0, .hi = 50, .lo_open = true},
      {.path = "drones[].radius", .type = T::Number, .doc = "m, hull plus tracking error", .def = "0.35", .lo = 0.05, .hi = 2},

      {.path = "timeline", .type = T::ObjectList, .doc = "director requests"},
      {.path = "timeline[].t", .type = T::Number, .doc = "time, s", .lo = 0, .hi = 3600, .required = true},
      {.path = "timeline[].drone", .type = T::String, .doc = "drone name", .def = "the first drone"},
      {.path = "timeline[].make_master", .type = T::String, .doc = "drone that becomes master"},
      {.path = "timeline[].speed", .type = T::Number, .doc = "speed input along a sketch, m/s", .lo = 0, .hi = 20},
      {.path = "timeline[].hold", .type = T::Bool, .doc = "stop and hover"},
      {.path = "timeline[].framing", .type = T::Object, .doc = "framing request"},
      {.path = "timeline[].framing.targets", .type = T::StringList, .doc = "1 or 2 target names", .lo = 1, .hi = 2, .required = true},
      {.path = "timeline[].framing.screen", .type = T::Vec2List, .doc = "screen positions, one per target, in [-1, 1]", .def = "thirds", .lo = -1, .hi = 1},
      {.path = "timeline[].framing.phi", .type = T::Number, .doc = "DTS phi (view angle), radians-like DTS parameter", .def = "0.1", .lo = -10, .hi = 10},
      {.path = "timeline[].framing.theta", .type = T::Number, .doc = "DTS theta", .def = "0.5", .lo = -10, .hi = 10},
      {.path = "timeline[].framing.distance", .type = T::Number, .doc = "m (one target)", .def = "3", .lo = 0, .hi = 1e3, .lo_open = true},
      {.path = "timeline[].framing.occlusion_weight", .type = T::Number, .doc = "w_o of the tau metric", .def = "0.5", .lo = 0, .hi = 1},
      {.path = "timeline[].framing.view_tolerance", .type = T::Number, .doc = "DTS units the viewpoint may move so the zero-roll camera places both targets (docs/toric.md); 0 keeps the asked view angle", .def = "0", .lo = 0, .hi = 2},
      {.path = "timeline[].sketch", .type = T::Object, .doc = "sketch request"},
      {.path = "timeline[].sketch.points", .type = T::Vec3List, .doc = "sketch polyline, m", .lo = -1e5, .hi = 1e5, .required = true},
      {.path = "timeline[].sketch.speed", .type = T::Number, .doc = "m/s along the sketch", .def = "1", .lo = 0, .hi = 20},
      {.path = "timeline[].sketch.targets", .type = T::StringList, .doc = "framed while flying (1 or 2)", .lo = 1, .hi = 2},
      {.path = "timeline[].sketch.screen", .type = T::Vec2List, .doc = "screen positions", .def = "thirds", .lo = -1, .hi = 1},
      {.path = "timeline[].sketch.phi", .type = T::Number, .doc = "DTS phi", .def = "0.1", .lo = -10, .hi = 10},
      {.path = "timeline[].sketch.theta", .type = T::Number, .doc = "DTS theta", .def = "0.5", .lo = -10, .hi = 10},
      {.path = "timeline[].sketch.distance", .type = T::Number, .doc = "m (one target)", .def = "3", .lo = 0, .hi = 1e3, .lo_open = true},
      {.path = "timeline[].sketch.occlusion_weight", .type = T::Number, .doc = "w_o", .def = "0.5", .lo = 0, .hi = 1},

      {.path = "shots", .type = T::ObjectList, .doc = "PNG from every drone's camera"},
      {.path = "shots[].t", .type = T::Number, .doc = "time, s", .lo = 0, .hi = 3600, .required = true},
      {.path = "shots[].name", .type = T::String, .doc = "file name stem: letters, digits, - and _", .def = "t<tenths>"},
  };
  return keys;
}

size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

namespace {

std::string_view parent_of(std::string_view path) {
  const size_t dot = path.rfind('.');
  return dot == std::string_view::npos ? std::string_view{} : path.substr(0, dot);
}
std::string_view leaf_of(std::string_view path) {
  const size_t dot = path.rfind('.');
  return dot == std::string_view::npos ? path : path.substr(dot + 1);
}

const KeySpec* find_key(std::string_view path) {
  for (const auto& k : scenario_keys())
    if (k.path == path) return &k;
  return nullptr;
}

class Validator {
 public:
  explicit Validator(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void error(const std::string& where, const std::string& what) const {
    throw HostError("scenario '" + file_ + "': " + (where.empty() ? std::string("top level") : where) + ": " + what);
  }

  // j is an object whose key rows have parent `pattern` ("" for the top level).
  void object(const json& j, const std::string& pattern, const std::string& where) const {
    if (!j.is_object()) error(where, "must be an object, got " + j.dump());
    for (const auto& [key, value] : j.items()) {
      const std::string row = pattern.empty() ? key : pattern + "." + key;
      const std::string at = where.empty() ? key : where + "." + key;
      const KeySpec* k = find_key(row);
      if (!k) error(at, "unknown key" + suggestion(pattern, key));
      if (!k->renamed_to.empty())
        error(at, "\"" + key + "\" is no longer read: use \"" + std::string(k->renamed_to) + "\"");
      this->value(value, *k, row, at);
    }
    for (const auto& k : scenario_keys())
      if (k.required && parent_of(k.path) == pattern && !j.contains(std::string(leaf_of(k.path))))
        error(where, "missing required key \"" + std::string(leaf_of(k.path)) + "\" (" + std::string(k.doc) + ")");
  }

 private:
  std::string suggestion(const std::string& pattern, const std::string& key) const {
    const KeySpec* best = nullptr;
    size_t best_d = 0;
    for (const auto& k : scenario_keys()) {
      if (parent_of(k.path) != pattern || !k.renamed_to.empty()) continue;
      const std::string_view leaf = leaf_of(k.path);
      size_t d = edit_distance(key, leaf);
      // A key that is the start of a known one ("fov" of "fov_deg") is one edit away, whatever
      // the length of the rest: that is the name the user meant more often than a short one.
      if (key.size() >= 3 && leaf.size() >= 3 && (leaf.substr(0, key.size()) == key || std::string_view(key).substr(0, leaf.size()) == leaf)) d = std::min<size_t>(d, 1);
      if (!best || d < best_d) best = &k, best_d = d;
    }
    if (!best) return "";
    // A far-off "closest" key is noise: list the known ones instead.
    if (best_d > std::max<size_t>(3, key.size() / 2)) {
      std::string all;
      for (const auto& k : scenario_keys())
        if (parent_of(k.path) == pattern && k.renamed_to.empty()) all += (all.empty() ? "" : ", ") + std::string(leaf_of(k.path));
      return "; known keys here: " + all;
    }
    return "; did you mean \"" + std::string(leaf_of(best->path)) + "\"?";
  }

  std::string range_text(const KeySpec& k) const {
    auto num = [](double v) {
      char b[32];
      std::snprintf(b, sizeof b, "%g", v);
      return std::string(b);
    };
    if (std::isinf(k.lo) && std::isinf(k.hi)) return "";
    if (std::isinf(k.hi)) return std::string(k.lo_open ? "> " : ">= ") + num(k.lo);
    if (std::isinf(k.lo)) return "<= " + num(k.hi);
    return std::string("in ") + (k.lo_open ? "(" : "[") + num(k.lo) + ", " + num(k.hi) + "]";
  }

  void number(const json& v, const KeySpec& k, const std::string& at, bool integer) const {
    if (!v.is_number() || (integer && !v.is_number_integer()))
      error(at, std::string("must be ") + (integer ? "an integer" : "a number") + ", got " + v.dump());
    const double x = v.get<double>();
    if (!std::isfinite(x) || x < k.lo || x > k.hi || (k.lo_open && x == k.lo))
      error(at, "must be " + range_text(k) + ", got " + v.dump());
  }

  void numbers(const json& v, const KeySpec& k, const std::string& at, size_t n) const {
    if (!v.is_array() || v.size() != n)
      error(at, "must be an array of " + std::to_string(n) + " numbers, got " + v.dump());
    KeySpec element = k;
    element.lo_open = false;
    for (size_t i = 0; i < n; ++i) number(v[i], element, at + "[" + std::to_string(i) + "]", false);
  }

  void value(const json& v, const KeySpec& k, const std::string& row, const std::string& at) const {
    switch (k.type) {
      case T::Number: return number(v, k, at, false);
      case T::Integer: return number(v, k, at, true);
      case T::String: {
        if (!v.is_string()) error(at, "must be a string, got " + v.dump());
        if (!k.choices.empty()) {
          const std::string s = v.get<std::string>(), choices = "|" + std::string(k.choices) + "|";
          if (choices.find("|" + s + "|") == std::string::npos)
            error(at, "must be one of " + std::string(k.choices) + ", got \"" + s + "\"");
        }
        return;
      }
      case T::Bool:
        if (!v.is_boolean()) error(at, "must be true or false, got " + v.dump());
        return;
      case T::Vec3: return numbers(v, k, at, 3);
      case T::Range:
        numbers(v, k, at, 2);
        if (v[0].get<double>() > v[1].get<double>()) error(at, "must be [min, max] with min <= max, got " + v.dump());
        return;
      case T::Vec2List:
      case T::Vec3List:
        if (!v.is_array() || v.empty()) error(at, "must be a non-empty array of points, got " + v.dump());
        for (size_t i = 0; i < v.size(); ++i) numbers(v[i], k, at + "[" + std::to_string(i) + "]", k.type == T::Vec2List ? 2 : 3);
        return;
      case T::StringList:
        if (!v.is_array() || v.size() < static_cast<size_t>(k.lo) || v.size() > static_cast<size_t>(k.hi))
          error(at, "must list " + std::to_string(static_cast<int>(k.lo)) + " to " + std::to_string(static_cast<int>(k.hi)) +
                        " names, got " + v.dump());
        for (size_t i = 0; i < v.size(); ++i)
          if (!v[i].is_string()) error(at + "[" + std::to_string(i) + "]", "must be a name (string), got " + v[i].dump());
        return;
      case T::Object: return object(v, row, at);
      case T::ObjectList:
        if (!v.is_array()) error(at, "must be an array of objects, got " + v.dump());
        for (size_t i = 0; i < v.size(); ++i) object(v[i], row + "[]", at + "[" + std::to_string(i) + "]");
        return;
    }
  }

  std::string file_;
};

}  // namespace

void validate_scenario(const json& doc, const std::string& file) {
  Validator v(file);
  v.object(doc, "", "");
  check_scenario_semantics(doc, file);
}

void check_scenario_semantics(const json& doc, const std::string& file) {
  const Validator v(file);
  const auto names_of = [&](const char* list, const char* prefix) {
    std::vector<std::string> names;
    const json& items = doc.value(list, json::array());
    for (size_t i = 0; i < items.size(); ++i) {
      const std::string name = items[i].value("name", prefix + std::to_string(i));
      if (std::find(names.begin(), names.end(), name) != names.end())
        v.error(std::string(list) + "[" + std::to_string(i) + "].name", "duplicate name \"" + name + "\"");
      names.push_back(name);
    }
    return names;
  };
  const auto drones = names_of("drones", "drone");
  const auto targets = names_of("targets", "T");
  names_of("shots", "t");
  if (drones.empty()) v.error("drones", "needs at least one drone");
  int masters = 0;
  for (const auto& d : doc["drones"]) masters += d.value("role", std::string("master")) == "master";
  if (masters != 1)
    v.error("drones", "needs exactly one drone with \"role\": \"master\" (unset means master), found " + std::to_string(masters));
  const json& targets_json = doc.value("targets", json::array());
  for (size_t i = 0; i < targets_json.size(); ++i) {
    const json& t = targets_json[i];
    const std::string at = "targets[" + std::to_string(i) + "]";
    if (t.contains("bvh") == t.contains("waypoints")) v.error(at, "needs exactly one of \"waypoints\" or \"bvh\"");
  }
  const json& obstacles = doc.value("obstacles", json::array());
  for (size_t i = 0; i < obstacles.size(); ++i)
    if (obstacles[i].contains("centre") == obstacles[i].contains("waypoints"))
      v.error("obstacles[" + std::to_string(i) + "]", "needs exactly one of \"centre\" or \"waypoints\"");
  const auto known = [](const std::vector<std::string>& names, const std::string& n) {
    return std::find(names.begin(), names.end(), n) != names.end();
  };
  const json& timeline = doc.value("timeline", json::array());
  for (size_t i = 0; i < timeline.size(); ++i) {
    const json& e = timeline[i];
    const std::string at = "timeline[" + std::to_string(i) + "]";
    int actions = 0;
    for (const char* a : {"framing", "sketch", "speed", "hold", "make_master"}) actions += e.contains(a);
    if (actions != 1) v.error(at, "needs exactly one of framing, sketch, speed, hold, make_master; has " + std::to_string(actions));
    if (e.contains("hold") && !e["hold"].get<bool>()) v.error(at + ".hold", "only \"hold\": true means something");
    for (const char* who : {"drone", "make_master"})
      if (e.contains(who) && !known(drones, e[who].get<std::string>()))
        v.error(at + "." + who, "unknown drone \"" + e[who].get<std::string>() + "\"");
    for (const char* req : {"framing", "sketch"}) {
      if (!e.contains(req) || !e[req].contains("targets")) continue;
      const json& r = e[req];
      for (const auto& n : r["targets"])
        if (!known(targets, n.get<std::string>()))
          v.error(at + "." + req + ".targets", "unknown target \"" + n.get<std::string>() + "\"");
      if (r.contains("screen") && r["screen"].size() != r["targets"].size())
        v.error(at + "." + req + ".screen", "has " + std::to_string(r["screen"].size()) + " positions for " +
                                                std::to_string(r["targets"].size()) + " targets");
    }
    if (e.contains("sketch") && e["sketch"].contains("screen") && !e["sketch"].contains("targets"))
      v.error(at + ".sketch.screen", "needs \"targets\" to place on the screen");
  }
  // Shot and drone names become file names inside the output folder: no separators, no "..".
  for (const char* list : {"shots", "drones"}) {
    const json& items = doc.value(list, json::array());
    for (size_t i = 0; i < items.size(); ++i) {
      if (!items[i].contains("name")) continue;
      const std::string n = items[i]["name"].get<std::string>();
      const bool plain = !n.empty() && n.size() <= 100 && std::all_of(n.begin(), n.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_';
      });
      if (!plain)
        v.error(std::string(list) + "[" + std::to_string(i) + "].name",
                "must be 1-100 letters, digits, - or _ (it names a file in the output folder), got \"" + n + "\"");
    }
  }
}

namespace {

json schema_of(const KeySpec& k, const std::string& row);

json object_schema(const std::string& pattern, const std::string& doc) {
  json props = json::object(), required = json::array();
  for (const auto& k : scenario_keys()) {
    if (parent_of(k.path) != pattern) continue;
    const std::string leaf(leaf_of(k.path));
    if (!k.renamed_to.empty()) {
      props[leaf] = {{"not", json::object()}, {"description", "renamed: use " + std::string(k.renamed_to)}};
      continue;
    }
    props[leaf] = schema_of(k, std::string(k.path));
    if (k.required) required.push_back(leaf);
  }
  json s = {{"type", "object"}, {"additionalProperties", false}, {"properties", props}};
  if (!doc.empty()) s["description"] = doc;
  if (!required.empty()) s["required"] = required;
  return s;
}

json number_schema(const KeySpec& k, bool integer) {
  json s = {{"type", integer ? "integer" : "number"}};
  if (!std::isinf(k.lo)) s[k.lo_open ? "exclusiveMinimum" : "minimum"] = k.lo;
  if (!std::isinf(k.hi)) s["maximum"] = k.hi;
  return s;
}

json points_schema(const KeySpec& k, int n) {
  KeySpec element = k;
  element.lo_open = false;
  return {{"type", "array"}, {"items", number_schema(element, false)}, {"minItems", n}, {"maxItems", n}};
}

json schema_of(const KeySpec& k, const std::string& row) {
  json s;
  switch (k.type) {
    case T::Number: s = number_schema(k, false); break;
    case T::Integer: s = number_schema(k, true); break;
    case T::String: {
      s = {{"type", "string"}};
      if (!k.choices.empty()) {
        json e = json::array();
        std::string c(k.choices);
        for (size_t p = 0; p <= c.size();) {
          const size_t bar = std::min(c.find('|', p), c.size());
          e.push_back(c.substr(p, bar - p));
          p = bar + 1;
        }
        s["enum"] = e;
      }
      break;
    }
    case T::Bool: s = {{"type", "boolean"}}; break;
    case T::Vec3: s = points_schema(k, 3); break;
    case T::Range: s = points_schema(k, 2); break;
    case T::Vec2List: s = {{"type", "array"}, {"minItems", 1}, {"items", points_schema(k, 2)}}; break;
    case T::Vec3List: s = {{"type", "array"}, {"minItems", 1}, {"items", points_schema(k, 3)}}; break;
    case T::StringList:
      s = {{"type", "array"}, {"items", {{"type", "string"}}}, {"minItems", static_cast<int>(k.lo)}, {"maxItems", static_cast<int>(k.hi)}};
      break;
    case T::Object: s = object_schema(row, ""); break;
    case T::ObjectList: s = {{"type", "array"}, {"items", object_schema(row + "[]", "")}}; break;
  }
  std::string d(k.doc);
  if (!k.def.empty()) d += " (default " + std::string(k.def) + ")";
  s["description"] = d;
  return s;
}

}  // namespace

json scenario_schema() {
  json s = object_schema("", "A dronecine-host scenario (generated by `dronecine-host schema` from host/src/scenario_keys.cpp)");
  s["$schema"] = "https://json-schema.org/draft/2020-12/schema";
  s["$id"] = "https://dronecine.invalid/scenario.schema.json";
  s["title"] = "dronecine scenario";
  return s;
}

}  // namespace host
