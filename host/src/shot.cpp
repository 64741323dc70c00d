#include "shot.hpp"

#include <cmath>
#include <cstdio>

namespace host {

Rgb actor_colour(int k) {
  static const Rgb palette[] = {{50, 90, 200}, {200, 60, 60}, {60, 160, 80}, {150, 100, 40}};
  return palette[k % 4];
}

Rgb drone_colour(int k) {
  static const Rgb palette[] = {{235, 120, 20}, {20, 150, 160}, {150, 70, 180}, {110, 110, 30}};
  return palette[k % 4];
}

std::string timecode(double t, double fps) {
  if (!(fps > 0)) fps = 30;
  const long frames = std::lround(std::max(0.0, t) * fps), per_s = std::max(1L, std::lround(fps));
  const long s = frames / per_s;
  char b[96];
  std::snprintf(b, sizeof b, "%02ld:%02ld:%02ld:%02ld", s / 3600, s / 60 % 60, s % 60, frames % per_s);
  return b;
}

const char* mode_name(int m) {
  switch (m) {
    case DC_MODE_FRAMING: return "framing";
    case DC_MODE_SKETCH: return "sketch";
    default: return "idle";
  }
}

std::vector<std::string> framing_names(const Context& ctx) {
  int32_t n = 0;
  if (dc_framing_library_count(ctx.get(), &n) != DC_OK) {
    dc_last_error(ctx.get());
    return {};
  }
  std::vector<std::string> names;
  for (int32_t i = 0; i < n; ++i) {
    dc_framing_info info{};
    info.size = sizeof info;
    ctx.check(dc_framing_library_get(ctx.get(), i, &info), "dc_framing_library_get");
    names.push_back(info.name);
  }
  return names;
}

ShotOverlay overlay_of(const std::string& drone, const dc_drone_output& out, const std::vector<std::string>& framings,
                       const std::vector<ShotActor>& actors, const std::vector<dc_target_id>& actor_ids) {
  ShotOverlay o;
  const std::string role = out.role == DC_ROLE_MASTER ? "master" : "slave";
  o.title = drone + (drone == role ? "" : " (" + role + ")") + " · " + mode_name(out.mode);
  if (out.framing >= 0 && out.framing < static_cast<int>(framings.size())) o.title += " · " + framings[out.framing];
  if (out.mode != DC_MODE_IDLE) {
    o.status = std::string("plan ") + dc_plan_status_name(out.plan_status) + ", " + std::to_string(out.replans) +
               (out.replans == 1 ? " replan" : " replans");
    if (out.hard_conflicts > 0) o.status += ", " + std::to_string(out.hard_conflicts) + " hard conflicts";
  }
  o.actors = actors;
  for (int k = 0; k < out.framed_count && k < 2; ++k) {
    o.wanted.push_back(out.framed_screen[k]);
    std::string whose = "?";
    for (size_t a = 0; a < actor_ids.size() && a < actors.size(); ++a)
      if (actor_ids[a].index == out.framed[k].index && actor_ids[a].generation == out.framed[k].generation)
        whose = actors[a].name;
    o.wanted_of.push_back(whose + " wanted");
  }
  return o;
}

void draw_overlay(Image& img, const ShotCamera& cam, const ShotOverlay& o) {
  Pen pen(img.surface());
  const double w = img.width(), h = img.height(), u = std::max(10.0, h / 30);  // text size follows the frame
  const Rgb yellow{255, 225, 40}, white{255, 255, 255};
  if (o.thirds) {
    const Stroke guide{white, 1, 0.35, {4, 4}};
    for (int i = 1; i < 3; ++i) {
      pen.line(w * i / 3, 0, w * i / 3, h, guide);
      pen.line(0, h * i / 3, w, h * i / 3, guide);
    }
  }
  for (size_t k = 0; k < o.wanted.size(); ++k) {
    const dc_vec2 p = screen_to_pixel(cam, o.wanted[k].x, o.wanted[k].y);
    pen.symbol(Symbol::Cross, p.x, p.y, u * 1.6, {yellow, 2, 1, {}});
    if (k < o.wanted_of.size())
      pen.text(p.x + u * 0.6, p.y + u * 0.4, o.wanted_of[k], {u * 0.8, yellow, false, Anchor::TopLeft, 0.45, {}});
  }
  for (const auto& a : o.actors) {
    const auto p = project(cam, a.head);
    if (!p || p->x < -u || p->y < -u || p->x > w + u || p->y > h + u) continue;
    pen.symbol(Symbol::Ring, p->x, p->y, u * 1.3, {white, 1.5, 0.9, {}});
    pen.text(p->x, p->y - u * 0.9, a.name, {u * 0.9, white, true, Anchor::Bottom, 0.5, a.colour});
  }
  pen.text(u * 0.5, u * 0.5, o.title, {u, white, true, Anchor::TopLeft, 0.55, {}});
  if (!o.status.empty()) pen.text(u * 0.5, u * 2.0, o.status, {u * 0.85, white, false, Anchor::TopLeft, 0.55, {}});
  if (!o.time.empty()) pen.text(w - u * 0.5, h - u * 0.5, o.time, {u, white, false, Anchor::BottomRight, 0.55, {}});
  if (o.legend) {
    const Stroke cross{yellow, 2, 1, {}}, ring{white, 1.5, 1, {}}, thirds{white, 1, 0.6, {3, 3}};
    std::vector<LegendEntry> entries;
    if (!o.wanted.empty()) entries.push_back(LegendEntry{Symbol::Cross, cross, o.wanted_legend});
    if (!o.actors.empty()) entries.push_back(LegendEntry{Symbol::Ring, ring, "actor's head (framed point)"});
    if (o.thirds) entries.push_back(LegendEntry{Symbol::Line, thirds, "thirds"});
    pen.legend(u * 0.5, h - u * 0.5, entries, Anchor::BottomLeft, u * 0.75, true);
  }
}

}  // namespace host
