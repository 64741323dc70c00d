#include "plot.hpp"

#include <algorithm>
#include <cmath>

namespace host {

void write_line_plot(const std::string& path, const PlotAxes& axes, const std::vector<Series>& series) {
  double xlo = INFINITY, xhi = -INFINITY, ylo = 0, yhi = -INFINITY;
  for (const auto& s : series) {
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      xlo = std::min(xlo, s.x[i]);
      xhi = std::max(xhi, s.x[i]);
      ylo = std::min(ylo, s.y[i]);
      yhi = std::max(yhi, s.y[i]);
    }
  }
  if (!(xhi > xlo)) xlo = 0, xhi = std::isfinite(xhi) && xhi > 0 ? xhi : 1;
  if (!(yhi > ylo)) yhi = ylo + 1;
  if (std::isfinite(axes.y_min)) ylo = axes.y_min;
  if (std::isfinite(axes.y_max)) yhi = axes.y_max;
  // Round the drawn range out to whole ticks, so the axes end on labelled values.
  const double xs = nice_step(xhi - xlo, 8), ys = nice_step(yhi - ylo, 5);
  xlo = std::floor(xlo / xs + 1e-9) * xs;
  xhi = std::ceil(xhi / xs - 1e-9) * xs;
  if (!std::isfinite(axes.y_min)) ylo = std::floor(ylo / ys + 1e-9) * ys;
  if (!std::isfinite(axes.y_max)) yhi = std::ceil(yhi / ys - 1e-9) * ys;

  // The legend's width decides the page's: measured on a scratch surface first.
  double legend_w = 0;
  {
    cairo_surface_t* scratch = cairo_image_surface_create(CAIRO_FORMAT_RGB24, 1, 1);
    Pen m(scratch);
    for (const auto& s : series) legend_w = std::max(legend_w, m.measure(s.name, 12, false).first);
    cairo_surface_destroy(scratch);
  }
  legend_w += 60;
  const double left = 70, top = 60, w = 600, h = 260;
  VectorFile file(path, left + w + legend_w + 20, top + h + 60);
  Pen& pen = file.pen();
  const auto X = [&](double x) { return left + (x - xlo) / (xhi - xlo) * w; };
  const auto Y = [&](double y) { return top + h - (y - ylo) / (yhi - ylo) * h; };
  const Stroke grid{{225, 225, 225}, 1, 1, {}}, axis{{40, 40, 40}, 1.2, 1, {}};
  const TextStyle tick{11, {60, 60, 60}, false, Anchor::Top, 0, {}};
  for (double v : nice_ticks(xlo, xhi, 8)) {
    pen.line(X(v), top, X(v), top + h, grid);
    pen.line(X(v), top + h, X(v), top + h + 5, axis);
    pen.text(X(v), top + h + 8, tick_label(v, xs), tick);
  }
  TextStyle ytick = tick;
  ytick.anchor = Anchor::Right;
  for (double v : nice_ticks(ylo, yhi, 5)) {
    pen.line(left, Y(v), left + w, Y(v), grid);
    pen.line(left - 5, Y(v), left, Y(v), axis);
    pen.text(left - 8, Y(v), tick_label(v, ys), ytick);
  }
  pen.frame(left, top, w, h, axis);
  pen.text(left + w / 2, top + h + 30, axes.x_label, {12, {20, 20, 20}, false, Anchor::Top, 0, {}});
  pen.text(left, top - 10, axes.y_label, {12, {20, 20, 20}, false, Anchor::BottomLeft, 0, {}});
  pen.text(left, 10, axes.title, {15, {0, 0, 0}, true, Anchor::TopLeft, 0, {}});
  cairo_save(pen.cr());
  cairo_rectangle(pen.cr(), left, top, w, h);
  cairo_clip(pen.cr());
  std::vector<LegendEntry> legend;
  for (const auto& s : series) {
    std::vector<std::pair<double, double>> pts;
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i)
      if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) pts.push_back({X(s.x[i]), Y(s.y[i])});
    const Stroke st{s.colour, 2, 1, s.dash};
    pen.polyline(pts, st);
    legend.push_back({Symbol::Line, st, s.name});
  }
  cairo_restore(pen.cr());
  pen.legend(left + w + 16, top, legend, Anchor::TopLeft);
  file.finish();
}

}  // namespace host
