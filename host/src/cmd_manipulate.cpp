// dronecine-host manipulate SCENE --targets X,Y,Z;X,Y,Z [--from X,Y,Z | --dts ALPHA_DEG,PHI,THETA]
//   --ops "dolly:1.2,view:0.1,0,position@1:0.2,0.1" [--sequence FILE.json] -o OUTDIR
// Applies a sequence of through-the-lens manipulations (dc_manipulate) to a starting framing
// and renders the shot before and after each one with the targets marked.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "render.hpp"
#include "shot.hpp"

namespace host {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180;

struct Op {
  int32_t kind = DC_MANIP_DOLLY;
  int32_t selected = 0;
  dc_vec2 value{0, 0};
  std::string text;  // as written, for the log
};

// User-facing op names; pan, tilt and gimbal take degrees, the rest take the ABI's units.
const std::map<std::string, int32_t>& op_names() {
  static const std::map<std::string, int32_t> m{
      {"view", DC_MANIP_VIEW_ANGLE}, {"position", DC_MANIP_POSITION}, {"dolly", DC_MANIP_DOLLY},
      {"forward", DC_MANIP_FORWARD}, {"left", DC_MANIP_LEFT},         {"up", DC_MANIP_UP},
      {"pan", DC_MANIP_PAN},         {"tilt", DC_MANIP_TILT},         {"gimbal", DC_MANIP_GIMBAL_TILT}};
  return m;
}

int value_count(int32_t kind) { return kind == DC_MANIP_VIEW_ANGLE || kind == DC_MANIP_POSITION ? 2 : 1; }
bool in_degrees(int32_t kind) { return kind == DC_MANIP_PAN || kind == DC_MANIP_TILT || kind == DC_MANIP_GIMBAL_TILT; }

double parse_number(const std::string& s, const std::string& where) {
  try {
    size_t used = 0;
    const double v = std::stod(s, &used);
    if (used == s.size() && std::isfinite(v)) return v;
  } catch (const std::exception&) {
  }
  throw HostError(where + ": '" + s + "' is not a finite number");
}

// "name[@target]" -> kind and selected target.
Op make_op(const std::string& head, const std::string& where) {
  Op op;
  std::string name = head;
  if (const auto at = head.find('@'); at != std::string::npos) {
    name = head.substr(0, at);
    const std::string t = head.substr(at + 1);
    if (t == "0" || t == "A" || t == "a") op.selected = 0;
    else if (t == "1" || t == "B" || t == "b") op.selected = 1;
    else throw HostError(where + ": target after '@' must be 0/A or 1/B, got '" + t + "'");
  }
  const auto it = op_names().find(name);
  if (it == op_names().end()) {
    std::string known;
    for (const auto& [n, k] : op_names()) known += (known.empty() ? "" : ", ") + n;
    throw HostError(where + ": unknown manipulation '" + name + "' (known: " + known + ")");
  }
  op.kind = it->second;
  return op;
}

void set_values(Op& op, const std::vector<double>& v, const std::string& where) {
  if (static_cast<int>(v.size()) != value_count(op.kind))
    throw HostError(where + ": " + dc_manipulation_kind_name(op.kind) + " takes " + std::to_string(value_count(op.kind)) +
                    " value(s), got " + std::to_string(v.size()));
  const double scale = in_degrees(op.kind) ? kDeg : 1.0;
  op.value = {v[0] * scale, v.size() > 1 ? v[1] : 0.0};
}

// "dolly:1.2,view:0.1,0,position@1:0.2,0.1": a token with ':' starts an op, the plain numbers
// after it are its further values.
std::vector<Op> parse_ops(const std::string& text) {
  std::vector<Op> ops;
  std::vector<std::vector<double>> values;
  std::stringstream ss(text);
  std::string tok;
  while (std::getline(ss, tok, ',')) {
    tok.erase(std::remove_if(tok.begin(), tok.end(), ::isspace), tok.end());
    if (tok.empty()) continue;
    const auto colon = tok.find(':');
    if (colon != std::string::npos) {
      ops.push_back(make_op(tok.substr(0, colon), "--ops"));
      ops.back().text = tok;
      values.push_back({parse_number(tok.substr(colon + 1), "--ops " + tok)});
    } else {
      if (ops.empty()) throw HostError("--ops must start with NAME:VALUE, got '" + tok + "'");
      values.back().push_back(parse_number(tok, "--ops " + ops.back().text));
      ops.back().text += "," + tok;
    }
  }
  for (size_t i = 0; i < ops.size(); ++i) set_values(ops[i], values[i], "--ops " + ops[i].text);
  return ops;
}

dc_vec3 json_vec3(const nlohmann::json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 3 || !j[0].is_number() || !j[1].is_number() || !j[2].is_number())
    throw HostError(where + " must be an array of three numbers");
  return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
}

struct Sequence {
  std::vector<dc_vec3> targets;
  std::optional<dc_vec3> from;
  std::vector<Op> ops;
};

// {"targets": [[x,y,z], ...], "from": [x,y,z], "ops": [{"kind": "dolly", "value": [1.2], "target": 1}]}
Sequence load_sequence(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw HostError("--sequence: cannot open '" + path + "'");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const std::exception& e) {
    throw HostError("--sequence '" + path + "' is not valid JSON: " + e.what());
  }
  Sequence s;
  if (j.contains("targets")) {
    if (!j["targets"].is_array()) throw HostError(path + ": targets must be an array");
    for (size_t i = 0; i < j["targets"].size(); ++i) s.targets.push_back(json_vec3(j["targets"][i], path + ": targets[" + std::to_string(i) + "]"));
  }
  if (j.contains("from")) s.from = json_vec3(j["from"], path + ": from");
  if (!j.contains("ops") || !j["ops"].is_array()) throw HostError(path + ": needs an \"ops\" array");
  for (size_t i = 0; i < j["ops"].size(); ++i) {
    const auto& o = j["ops"][i];
    const std::string where = path + ": ops[" + std::to_string(i) + "]";
    if (!o.is_object() || !o.contains("kind") || !o["kind"].is_string()) throw HostError(where + " needs a \"kind\" string");
    std::string head = o["kind"].get<std::string>();
    if (o.contains("target")) head += "@" + (o["target"].is_number() ? std::to_string(o["target"].get<int>()) : o["target"].get<std::string>());
    Op op = make_op(head, where);
    std::vector<double> v;
    if (!o.contains("value")) throw HostError(where + " needs a \"value\"");
    if (o["value"].is_number()) v.push_back(o["value"].get<double>());
    else if (o["value"].is_array())
      for (const auto& x : o["value"]) {
        if (!x.is_number()) throw HostError(where + ": value entries must be numbers");
        v.push_back(x.get<double>());
      }
    else throw HostError(where + ": value must be a number or an array of numbers");
    set_values(op, v, where);
    op.text = o.dump();
    s.ops.push_back(op);
  }
  return s;
}

std::vector<dc_vec3> parse_targets(const std::string& text) {
  std::vector<dc_vec3> out;
  std::stringstream ss(text);
  std::string part;
  while (std::getline(ss, part, ';'))
    if (!part.empty()) out.push_back(parse_vec3(part, "--targets"));
  return out;
}

std::string fmt(const char* f, double a, double b = 0, double c = 0, double d = 0, double e = 0) {
  char buf[160];
  std::snprintf(buf, sizeof buf, f, a, b, c, d, e);
  return buf;
}

std::string pose_text(const dc_manipulation_pose& p) {
  return fmt("(%.3f, %.3f, %.3f) yaw %.2f tilt %.2f deg", p.position.x, p.position.y, p.position.z, p.yaw / kDeg, p.tilt / kDeg);
}

struct Opts {
  std::string scene, targets, from, dts, ops, sequence, out = "manipulate_out";
  double fov = 80, tilt_min = -60, tilt_max = 30, safety = 1.0, radius = 0.3;
  int width = 640, height = 360, up = -1;
};

// The shot from pose p with the targets circled and labelled, and a caption.
Image shot(const Context& ctx, const Opts& o, const dc_manipulation_pose& p, const std::vector<dc_vec3>& targets,
           const std::string& caption) {
  ShotCamera cam;
  cam.position = p.position;
  cam.yaw = p.yaw;
  cam.tilt = p.tilt;
  cam.fov_deg = o.fov;
  cam.width = o.width;
  cam.height = o.height;
  Image img = render(ctx, cam);
  Pen pen(img.surface());
  const double u = std::max(10.0, o.height / 30.0);
  for (size_t i = 0; i < targets.size(); ++i) {
    const auto px = project(cam, targets[i]);
    if (!px) continue;
    const Rgb c = actor_colour(static_cast<int>(i));
    pen.symbol(Symbol::Ring, px->x, px->y, 2 * u, {c, 2.5, 1, {}});
    pen.text(px->x + u, px->y - u, i == 0 ? "A" : "B", {u, {255, 255, 255}, true, Anchor::BottomLeft, 0.6, c});
  }
  pen.text(u / 2, u / 2, caption, {u, {255, 255, 255}, true, Anchor::TopLeft, 0.55, {}});
  pen.text(u / 2, o.height - u / 2, pose_text(p), {0.8 * u, {255, 255, 255}, false, Anchor::BottomLeft, 0.55, {}});
  if (!targets.empty())
    pen.legend(o.width - u / 2, u / 2, {{Symbol::Ring, {{200, 200, 200}, 2.5, 1, {}}, "target (where it projects)"}},
               Anchor::TopRight, 0.75 * u, true);
  return img;
}

// Starting framing: a look-at from --from at the targets' midpoint, or a DTS position
// (two targets) looking at the midpoint.
dc_manipulation_pose start_pose(const Context& ctx, const Opts& o, const std::vector<dc_vec3>& t,
                                const std::optional<dc_vec3>& from) {
  dc_vec3 mid{0, 0, 0};
  for (const auto& p : t) mid = {mid.x + p.x / t.size(), mid.y + p.y / t.size(), mid.z + p.z / t.size()};
  dc_vec3 eye;
  if (from) {
    eye = *from;
  } else {
    if (t.size() != 2) throw HostError("a one-target start needs --from X,Y,Z");
    const dc_vec3 c = parse_vec3(o.dts.empty() ? "35,0.15,0.5" : o.dts, "--dts");
    ctx.check(dc_dts_to_world(ctx.get(), t[0], t[1], o.safety, {c.x * kDeg, c.y, c.z}, &eye), "DTS start position");
  }
  ShotCamera cam;
  look_at(cam, eye, mid);
  return {eye, cam.yaw, std::clamp(cam.tilt, o.tilt_min * kDeg, o.tilt_max * kDeg)};
}

int run(const Opts& o) {
  Sequence seq;
  if (!o.sequence.empty()) seq = load_sequence(o.sequence);
  if (!o.targets.empty()) seq.targets = parse_targets(o.targets);
  if (!o.from.empty()) seq.from = parse_vec3(o.from, "--from");
  if (!o.ops.empty()) seq.ops = parse_ops(o.ops);
  if (seq.targets.empty() || seq.targets.size() > 2)
    throw HostError("give 1 or 2 targets (--targets X,Y,Z;X,Y,Z or \"targets\" in the sequence file), got " +
                    std::to_string(seq.targets.size()));
  if (seq.ops.empty()) throw HostError("no manipulations: give --ops or a --sequence file with \"ops\"");
  if (!o.dts.empty() && seq.from) throw HostError("--dts and --from both give the start; choose one");

  Context ctx;
  load_scene(ctx, o.scene, o.up);
  std::filesystem::create_directories(o.out);
  const auto path = [&](const std::string& name) { return (std::filesystem::path(o.out) / name).string(); };

  dc_manipulation_pose pose = start_pose(ctx, o, seq.targets, seq.from);
  const dc_manipulation_pose first = pose;
  std::printf("start  %s\n", pose_text(pose).c_str());
  Image before = shot(ctx, o, pose, seq.targets, "start");
  before.save_png(path("step_00_start.png"));

  nlohmann::json log = nlohmann::json::array();
  int blocked = 0;
  for (size_t i = 0; i < seq.ops.size(); ++i) {
    const Op& op = seq.ops[i];
    if (op.selected >= static_cast<int>(seq.targets.size()))
      throw HostError("manipulation " + op.text + " selects target " + std::to_string(op.selected) + " but there are " +
                      std::to_string(seq.targets.size()));
    dc_manipulation m = dc_default_manipulation();
    m.kind = op.kind;
    m.target_count = static_cast<int32_t>(seq.targets.size());
    for (size_t k = 0; k < seq.targets.size(); ++k) m.targets[k] = seq.targets[k];
    m.selected = op.selected;
    m.safety_distance = o.safety;
    m.drone_radius = o.radius;
    m.fov_h = o.fov * kDeg;
    m.aspect = static_cast<double>(o.width) / o.height;
    m.tilt_min = o.tilt_min * kDeg;
    m.tilt_max = o.tilt_max * kDeg;
    m.start = m.previous = pose;  // each op is one interaction, started where the last one ended
    m.value = op.value;
    dc_manipulation_result r{};
    r.size = sizeof r;
    ctx.check(dc_manipulate(ctx.get(), &m, &r), "manipulation " + std::to_string(i + 1) + " (" + op.text + ")");
    const std::string status = std::string(r.blocked ? "blocked" : r.pushed ? "pushed" : "free") +
                               (r.exact ? ", exact" : ", approximate") + (r.moved ? "" : ", did not move");
    std::printf("%2zu %-8s %-22s %s  [%s]\n", i + 1, dc_manipulation_kind_name(op.kind), op.text.c_str(),
                pose_text(r.pose).c_str(), status.c_str());
    pose = r.pose;
    blocked += r.blocked;
    char name[64];
    std::snprintf(name, sizeof name, "step_%02zu_%s.png", i + 1, dc_manipulation_kind_name(op.kind));
    shot(ctx, o, pose, seq.targets, std::to_string(i + 1) + " " + op.text + " " + status).save_png(path(name));
    log.push_back({{"step", i + 1},
                   {"kind", dc_manipulation_kind_name(op.kind)},
                   {"op", op.text},
                   {"target", op.selected},
                   {"value", {op.value.x, op.value.y}},
                   {"position", {pose.position.x, pose.position.y, pose.position.z}},
                   {"yaw", pose.yaw},
                   {"tilt", pose.tilt},
                   {"moved", r.moved},
                   {"pushed", r.pushed},
                   {"blocked", r.blocked},
                   {"exact", r.exact},
                   {"control_space", r.control_space},
                   {"image", name}});
  }

  // Before | after, side by side.
  const Image after = shot(ctx, o, pose, seq.targets, "after " + std::to_string(seq.ops.size()) + " manipulations");
  Image pair(2 * o.width + 4, o.height, {255, 255, 255});
  pair.paste(before, 0, 0);
  pair.paste(after, o.width + 4, 0);
  pair.save_png(path("before_after.png"));
  nlohmann::json report{{"scene", o.scene},
                        {"start", {{"position", {first.position.x, first.position.y, first.position.z}},
                                   {"yaw", first.yaw},
                                   {"tilt", first.tilt}}},
                        {"steps", log}};
  std::ofstream(path("manipulate.json")) << report.dump(2) << "\n";
  std::printf("wrote %s: before_after.png, %zu step shots, manipulate.json (%d blocked)\n", o.out.c_str(),
              seq.ops.size() + 1, blocked);
  return 0;
}

const Register reg{{"manipulate", "Apply through-the-lens manipulations to a framing and render before/after shots",
                    [](CLI::App& app) {
                      auto o = std::make_shared<Opts>();
                      app.add_option("scene", o->scene, "scene file")->required();
                      app.add_option("--targets", o->targets, "1 or 2 target positions X,Y,Z;X,Y,Z (m)");
                      app.add_option("--from", o->from, "start position X,Y,Z (m), looking at the targets");
                      app.add_option("--dts", o->dts,
                                     "start at DTS ALPHA_DEG,PHI,THETA of the two targets (default 35,0.15,0.5)");
                      app.add_option("--ops", o->ops,
                                     "manipulations NAME[@A|B]:V[,V2]; names view (dphi,dtheta), position (sx,sy), "
                                     "dolly (size ratio), forward/left/up (m), pan/tilt/gimbal (deg)");
                      app.add_option("--sequence", o->sequence,
                                     "JSON file {targets, from, ops: [{kind, value, target}]}; options override it");
                      app.add_option("--fov", o->fov, "horizontal field of view (degrees)");
                      app.add_option("--tilt-min", o->tilt_min, "gimbal tilt minimum (degrees)");
                      app.add_option("--tilt-max", o->tilt_max, "gimbal tilt maximum (degrees)");
                      app.add_option("--safety", o->safety, "safety distance d_s to the targets (m)");
                      app.add_option("--radius", o->radius, "drone radius (m)");
                      app.add_option("--width", o->width, "image width (pixels)");
                      app.add_option("--height", o->height, "image height (pixels)");
                      app.add_option("--up", o->up, "asset up axis: 0 = Z, 1 = Y (default: from extension)");
                      app.add_option("-o,--output", o->out, "output folder");
                      return [o] {
                        if (o->width < 16 || o->height < 16) throw HostError("--width and --height must be >= 16");
                        return run(*o);
                      };
                    }}};

}  // namespace
}  // namespace host
