#include "draw.hpp"

#include <cairo-svg.h>
#include <fontconfig/fontconfig.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <mutex>

#include "command.hpp"

namespace host {

namespace {

// fontconfig resolves this to DejaVu Sans (fonts-dejavu-core), the font every picture uses.
constexpr const char* kFamily = "DejaVu Sans";

// cairo's font cache and fontconfig's configuration live until exit unless released;
// LeakSanitizer reports them as leaks of every process that drew text.
void release_font_caches() {
  cairo_debug_reset_static_data();
  FcFini();
}

void rgb(cairo_t* cr, Rgb c, double a) { cairo_set_source_rgba(cr, c.r / 255.0, c.g / 255.0, c.b / 255.0, a); }

}  // namespace

Rgb lighter(Rgb c, double f) {
  f = std::clamp(f, 0.0, 1.0);
  const auto mix = [f](uint8_t v) { return static_cast<uint8_t>(std::lround(v + (255 - v) * f)); };
  return {mix(c.r), mix(c.g), mix(c.b)};
}

Pen::Pen(cairo_surface_t* surface) : cr_(cairo_create(surface)) {
  cairo_set_line_join(cr_, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr_, CAIRO_LINE_CAP_ROUND);
}

Pen::~Pen() { cairo_destroy(cr_); }

void Pen::use(const Stroke& s) {
  rgb(cr_, s.colour, s.alpha);
  cairo_set_line_width(cr_, s.width);
  cairo_set_dash(cr_, s.dash.data(), static_cast<int>(s.dash.size()), 0);
}

void Pen::font(double size, bool bold) const {
  static std::once_flag once;
  std::call_once(once, [] { std::atexit(release_font_caches); });
  cairo_select_font_face(cr_, kFamily, CAIRO_FONT_SLANT_NORMAL, bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr_, size);
}

void Pen::line(double x0, double y0, double x1, double y1, const Stroke& s) {
  use(s);
  cairo_move_to(cr_, x0, y0);
  cairo_line_to(cr_, x1, y1);
  cairo_stroke(cr_);
}

void Pen::polyline(const std::vector<std::pair<double, double>>& pts, const Stroke& s) {
  if (pts.size() < 2) return;
  use(s);
  cairo_move_to(cr_, pts[0].first, pts[0].second);
  for (size_t i = 1; i < pts.size(); ++i) cairo_line_to(cr_, pts[i].first, pts[i].second);
  cairo_stroke(cr_);
}

void Pen::circle(double x, double y, double r, const Stroke& s) {
  use(s);
  cairo_new_sub_path(cr_);
  cairo_arc(cr_, x, y, r, 0, 2 * M_PI);
  cairo_stroke(cr_);
}

void Pen::disc(double x, double y, double r, Rgb c, double alpha) {
  rgb(cr_, c, alpha);
  cairo_new_sub_path(cr_);
  cairo_arc(cr_, x, y, r, 0, 2 * M_PI);
  cairo_fill(cr_);
}

void Pen::rect(double x, double y, double w, double h, Rgb fill, double alpha) {
  rgb(cr_, fill, alpha);
  cairo_rectangle(cr_, x, y, w, h);
  cairo_fill(cr_);
}

void Pen::frame(double x, double y, double w, double h, const Stroke& s) {
  use(s);
  cairo_rectangle(cr_, x, y, w, h);
  cairo_stroke(cr_);
}

void Pen::symbol(Symbol k, double x, double y, double size, const Stroke& s) {
  const double h = size / 2;
  switch (k) {
    case Symbol::Line:
      line(x - h, y, x + h, y, s);
      break;
    case Symbol::Cross:
      line(x - h, y, x + h, y, s);
      line(x, y - h, x, y + h, s);
      break;
    case Symbol::Ring:
      circle(x, y, h * 0.8, s);
      break;
    case Symbol::Disc:
      disc(x, y, h * 0.6, s.colour, s.alpha);
      break;
    case Symbol::Square:
      rgb(cr_, s.colour, s.alpha);
      cairo_rectangle(cr_, x - h * 0.55, y - h * 0.55, h * 1.1, h * 1.1);
      cairo_fill(cr_);
      break;
    case Symbol::Diamond:
      use(s);
      cairo_move_to(cr_, x, y - h * 0.8);
      cairo_line_to(cr_, x + h * 0.8, y);
      cairo_line_to(cr_, x, y + h * 0.8);
      cairo_line_to(cr_, x - h * 0.8, y);
      cairo_close_path(cr_);
      cairo_stroke(cr_);
      break;
    case Symbol::Triangle:
      rgb(cr_, s.colour, s.alpha);
      cairo_move_to(cr_, x, y - h * 0.8);
      cairo_line_to(cr_, x + h * 0.75, y + h * 0.6);
      cairo_line_to(cr_, x - h * 0.75, y + h * 0.6);
      cairo_close_path(cr_);
      cairo_fill(cr_);
      break;
    case Symbol::Patch:
      rgb(cr_, s.colour, s.alpha);
      cairo_rectangle(cr_, x - h, y - h * 0.6, size, h * 1.2);
      cairo_fill(cr_);
      break;
  }
}

std::pair<double, double> Pen::measure(const std::string& s, double size, bool bold) const {
  font(size, bold);
  cairo_text_extents_t e;
  cairo_text_extents(cr_, s.c_str(), &e);
  cairo_font_extents_t f;
  cairo_font_extents(cr_, &f);
  return {e.x_advance, f.ascent + f.descent};
}

std::pair<double, double> Pen::text(double x, double y, const std::string& s, const TextStyle& st) {
  const auto [w, h] = measure(s, st.size, st.bold);
  cairo_font_extents_t f;
  cairo_font_extents(cr_, &f);
  const int a = static_cast<int>(st.anchor);
  const double left = x - w * (a % 3) / 2.0, top = y - h * (a / 3) / 2.0;
  if (st.backdrop > 0) {
    const double pad = st.size * 0.25;
    rgb(cr_, st.backdrop_colour, st.backdrop);
    cairo_rectangle(cr_, left - pad, top - pad * 0.5, w + 2 * pad, h + pad);
    cairo_fill(cr_);
  }
  rgb(cr_, st.colour, 1.0);
  cairo_move_to(cr_, left, top + f.ascent);
  cairo_show_text(cr_, s.c_str());
  cairo_new_path(cr_);
  return {w, h};
}

std::pair<double, double> Pen::legend(double x, double y, const std::vector<LegendEntry>& entries, Anchor anchor,
                                      double size, bool dark) {
  if (entries.empty()) return {0, 0};
  const double pad = size * 0.6, sym = size * 1.6, row = size * 1.45;
  double tw = 0;
  for (const auto& e : entries) tw = std::max(tw, measure(e.label, size, false).first);
  const double w = pad * 3 + sym + tw, h = pad * 2 + row * entries.size();
  const int a = static_cast<int>(anchor);
  const double left = x - w * (a % 3) / 2.0, top = y - h * (a / 3) / 2.0;
  rect(left, top, w, h, dark ? Rgb{0, 0, 0} : Rgb{255, 255, 255}, dark ? 0.6 : 0.92);
  frame(left, top, w, h, {dark ? Rgb{200, 200, 200} : Rgb{120, 120, 120}, 0.8, 1.0, {}});
  for (size_t i = 0; i < entries.size(); ++i) {
    const double cy = top + pad + row * (i + 0.5);
    symbol(entries[i].symbol, left + pad + sym / 2, cy, sym * (entries[i].symbol == Symbol::Line ? 1.0 : 0.7),
           entries[i].stroke);
    text(left + pad * 2 + sym, cy, entries[i].label,
         {size, dark ? Rgb{255, 255, 255} : Rgb{20, 20, 20}, false, Anchor::Left, 0, {}});
  }
  return {w, h};
}

VectorFile::VectorFile(const std::string& path, double width, double height)
    : path_(path), w_(width), h_(height), surface_(cairo_svg_surface_create(path.c_str(), width, height)) {
  if (cairo_surface_status(surface_) != CAIRO_STATUS_SUCCESS) {
    const std::string why = cairo_status_to_string(cairo_surface_status(surface_));
    cairo_surface_destroy(surface_);
    throw HostError("cannot write '" + path + "': " + why);
  }
  // Pixels, not cairo's default points: a browser shows the file at the size it was drawn.
  cairo_svg_surface_set_document_unit(surface_, CAIRO_SVG_UNIT_PX);
  pen_ = new Pen(surface_);
  pen_->rect(0, 0, width, height, {255, 255, 255});
}

VectorFile::~VectorFile() {
  delete pen_;
  cairo_surface_destroy(surface_);
}

void VectorFile::finish() {
  if (finished_) return;
  finished_ = true;
  delete pen_;
  pen_ = nullptr;
  cairo_surface_finish(surface_);
  if (cairo_surface_status(surface_) != CAIRO_STATUS_SUCCESS)
    throw HostError("cannot write '" + path_ + "': " + cairo_status_to_string(cairo_surface_status(surface_)));
}

double nice_step(double span, int max_ticks) {
  if (!(span > 0) || !std::isfinite(span)) return 1;
  max_ticks = std::max(1, max_ticks);
  const double raw = span / max_ticks, p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= raw * (1 - 1e-9)) return m * p;
  return 10 * p;
}

std::vector<double> nice_ticks(double lo, double hi, int max_ticks) {
  std::vector<double> out;
  if (!(hi > lo)) return out;
  const double step = nice_step(hi - lo, max_ticks), eps = step * 1e-9;
  for (double k = std::ceil((lo - eps) / step); k * step <= hi + eps; k += 1)
    out.push_back(std::abs(k * step) < eps ? 0.0 : k * step);
  return out;
}

std::string tick_label(double v, double step) {
  const int decimals = std::clamp(static_cast<int>(std::ceil(-std::log10(step) - 1e-9)), 0, 6);
  char b[32];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return b;
}

}  // namespace host
