#include "topview.hpp"

#include <algorithm>
#include <cmath>

#include "image.hpp"
#include "roadmap_host.hpp"

namespace host {

namespace {

constexpr double kMapPixels = 760;   // the longer side of the map
constexpr double kLegendWidth = 330; // the panel right of the map
constexpr int kCell = 2;             // underlay cell side in page pixels

}  // namespace

TopView::TopView(const Context& ctx, const std::string& path, const std::string& title, TopViewOptions o) {
  dc_scene_info info{};
  info.size = sizeof info;
  ctx.check(dc_scene_get_info(ctx.get(), &info), "dc_scene_get_info");
  x0_ = info.bounds_min.x;
  y0_ = info.bounds_min.y;
  x1_ = info.bounds_max.x;
  y1_ = info.bounds_max.y;
  scale_ = kMapPixels / std::max({x1_ - x0_, y1_ - y0_, 1e-3});
  w_ = (x1_ - x0_) * scale_;
  h_ = (y1_ - y0_) * scale_;
  file_ = std::make_unique<VectorFile>(path, left_ + w_ + kLegendWidth, top_ + h_ + 64);
  pen().text(left_, 10, title, {15, {0, 0, 0}, true, Anchor::TopLeft, 0, {}});
  underlay(ctx, o, info.floor_z, info.bounds_max.z);
}

void TopView::underlay(const Context& ctx, const TopViewOptions& o, double floor_z, double top_z) {
  const int cw = std::max(1, static_cast<int>(std::ceil(w_ / kCell))), ch = std::max(1, static_cast<int>(std::ceil(h_ / kCell)));
  const double cell_m = kCell / scale_, height = std::max(top_z - floor_z, 1e-3);
  Image img(cw, ch, {255, 255, 255});
  // Roadmap coverage: the vertical extent of free space its spheres cover above each cell,
  // as a fraction of the room's height (overlaps counted once would need a z sweep; a clamp is
  // enough to show where the drones can go).
  std::vector<float> cover(static_cast<size_t>(cw) * ch, 0.f);
  if (o.roadmap)
    for (const auto& s : roadmap_spheres(ctx)) {
      const int i0 = std::max(0, static_cast<int>((s.centre.x - s.radius - x0_) / cell_m));
      const int i1 = std::min(cw - 1, static_cast<int>((s.centre.x + s.radius - x0_) / cell_m));
      const int j0 = std::max(0, static_cast<int>((y1_ - s.centre.y - s.radius) / cell_m));
      const int j1 = std::min(ch - 1, static_cast<int>((y1_ - s.centre.y + s.radius) / cell_m));
      for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i) {
          const double dx = x0_ + (i + 0.5) * cell_m - s.centre.x, dy = y1_ - (j + 0.5) * cell_m - s.centre.y;
          const double d2 = s.radius * s.radius - dx * dx - dy * dy;
          if (d2 > 0) cover[static_cast<size_t>(j) * cw + i] += static_cast<float>(2 * std::sqrt(d2) / height);
        }
    }
  // Static geometry: one ray down per cell from above the scene.
  std::vector<dc_vec3> origins(cw), dirs(cw, dc_vec3{0, 0, -1});
  std::vector<dc_ray_hit> hits(cw);
  for (int j = 0; j < ch; ++j) {
    for (int i = 0; i < cw; ++i) origins[i] = {x0_ + (i + 0.5) * cell_m, y1_ - (j + 0.5) * cell_m, top_z + 1.0};
    ctx.check(dc_scene_raycast(ctx.get(), origins.data(), dirs.data(), cw, 1e4, hits.data()), "top view ray casting");
    for (int i = 0; i < cw; ++i) {
      const dc_ray_hit& h = hits[i];
      const double c = std::min(1.0f, cover[static_cast<size_t>(j) * cw + i]);
      if (h.kind == DC_HIT_MESH && h.point.z > floor_z + 0.05) {
        const double f = std::clamp((h.point.z - floor_z) / height, 0.0, 1.0);
        const auto v = static_cast<uint8_t>(205 - 125 * f);
        img.set(i, j, {v, v, v});
      } else if (c > 0) {
        img.set(i, j, lighter({110, 160, 225}, 1 - 0.55 * (0.35 + 0.65 * c)));
      }
    }
  }
  if (o.graph) {
    Pen g(img.surface());
    const auto nodes = roadmap_nodes(ctx);
    const auto gx = [&](double x) { return (x - x0_) / cell_m; };
    const auto gy = [&](double y) { return (y1_ - y) / cell_m; };
    const Stroke edge{{40, 60, 110}, 0.35, 0.15, {}};  // 50k edges on the studio: faint, or they hide the coverage
    for (const auto& e : roadmap_edges(ctx)) g.line(gx(nodes[e.a].centre.x), gy(nodes[e.a].centre.y), gx(nodes[e.b].centre.x), gy(nodes[e.b].centre.y), edge);
    for (const auto& n : nodes) g.disc(gx(n.centre.x), gy(n.centre.y), 0.6, {20, 30, 60}, 0.5);
  }
  cairo_t* cr = pen().cr();
  cairo_save(cr);
  cairo_translate(cr, left_, top_);
  cairo_scale(cr, w_ / cw, h_ / ch);
  cairo_set_source_surface(cr, img.surface(), 0, 0);
  cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_NEAREST);
  cairo_paint(cr);
  cairo_restore(cr);
  legend(Symbol::Patch, {{130, 130, 130}, 1, 1, {}}, "static geometry (darker: taller)");
  if (o.roadmap) legend(Symbol::Patch, {lighter({110, 160, 225}, 0.45), 1, 1, {}}, "free space the roadmap covers");
  if (o.graph) legend(Symbol::Line, {{40, 60, 110}, 1, 0.6, {}}, "roadmap graph (portals, edges)");
}

void TopView::subtitle(const std::string& text) {
  pen().text(left_, 30, text, {12, {60, 60, 60}, false, Anchor::TopLeft, 0, {}});
}

void TopView::path(const std::vector<dc_vec3>& pts, const Stroke& s) {
  std::vector<std::pair<double, double>> xy;
  xy.reserve(pts.size());
  for (const auto& p : pts) xy.push_back({px(p.x), py(p.y)});
  pen().polyline(xy, s);
}

void TopView::mark(Symbol k, const dc_vec3& p, const Stroke& s, double size_px) { pen().symbol(k, px(p.x), py(p.y), size_px, s); }

void TopView::label(const dc_vec3& p, const std::string& text, Rgb colour, Anchor a) {
  const double off = 7 * ((static_cast<int>(a) % 3 == 0) ? 1 : (static_cast<int>(a) % 3 == 2 ? -1 : 0));
  pen().text(px(p.x) + off, py(p.y) - 5, text, {12, colour, true, a, 0.75, {255, 255, 255}});
}

void TopView::ring(const dc_vec3& c, double r, const Stroke& s) { pen().circle(px(c.x), py(c.y), metres(r), s); }

void TopView::legend(Symbol k, const Stroke& s, const std::string& label) {
  for (const auto& e : legend_)
    if (e.label == label) return;
  legend_.push_back({k, s, label});
}

void TopView::finish() {
  Pen& p = pen();
  const Stroke axis{{40, 40, 40}, 1.2, 1, {}};
  const TextStyle tick{11, {50, 50, 50}, false, Anchor::Top, 0, {}};
  const double xs = nice_step(x1_ - x0_, 10), ys = nice_step(y1_ - y0_, 10);
  for (double v : nice_ticks(x0_, x1_, 10)) {
    p.line(px(v), top_ + h_, px(v), top_ + h_ + 5, axis);
    p.text(px(v), top_ + h_ + 7, tick_label(v, xs), tick);
  }
  TextStyle yt = tick;
  yt.anchor = Anchor::Right;
  for (double v : nice_ticks(y0_, y1_, 10)) {
    p.line(left_ - 5, py(v), left_, py(v), axis);
    p.text(left_ - 8, py(v), tick_label(v, ys), yt);
  }
  p.frame(left_, top_, w_, h_, axis);
  p.text(left_ + w_ / 2, top_ + h_ + 24, "x (m)", {12, {20, 20, 20}, false, Anchor::Top, 0, {}});
  p.text(left_ - 8, top_ - 6, "y (m)", {12, {20, 20, 20}, false, Anchor::BottomRight, 0, {}});
  // Scale bar: a round length about a fifth of the map, bottom right of the panel.
  const double bar = nice_step((x1_ - x0_) / 5, 1), bx = left_ + w_ + 20, by = top_ + h_ - 10;
  p.rect(bx, by - 4, metres(bar) / 2, 4, {30, 30, 30});
  p.rect(bx + metres(bar) / 2, by - 4, metres(bar) / 2, 4, {255, 255, 255});
  p.frame(bx, by - 4, metres(bar), 4, {{30, 30, 30}, 1, 1, {}});
  p.text(bx, by - 8, "0", {11, {30, 30, 30}, false, Anchor::Bottom, 0, {}});
  p.text(bx + metres(bar), by - 8, tick_label(bar, bar) + " m", {11, {30, 30, 30}, false, Anchor::Bottom, 0, {}});
  p.legend(left_ + w_ + 14, top_, legend_, Anchor::TopLeft);
  file_->finish();
}

}  // namespace host
