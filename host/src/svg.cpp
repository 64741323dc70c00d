#include "svg.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "command.hpp"

namespace host {
namespace {

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", v);
  return b;
}

}  // namespace

std::string svg_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '&') out += "&amp;";
    else if (c == '\'') out += "&apos;";
    else out += c;
  }
  return out;
}

Svg::Svg(double x0, double y0, double x1, double y1, double px_per_m, double margin_px)
    : x0_(x0), y0_(y0), x1_(x1), y1_(y1), scale_(px_per_m), margin_(margin_px) {}

void Svg::rect(double x0, double y0, double x1, double y1, const std::string& style) {
  body_ += "<rect x='" + num(px(std::min(x0, x1))) + "' y='" + num(py(std::max(y0, y1))) + "' width='" +
           num(std::abs(x1 - x0) * scale_) + "' height='" + num(std::abs(y1 - y0) * scale_) + "' " + style + "/>\n";
}

void Svg::circle(double x, double y, double r, const std::string& style) {
  body_ += "<circle cx='" + num(px(x)) + "' cy='" + num(py(y)) + "' r='" + num(r * scale_) + "' " + style + "/>\n";
}

void Svg::line(double xa, double ya, double xb, double yb, const std::string& style) {
  body_ += "<line x1='" + num(px(xa)) + "' y1='" + num(py(ya)) + "' x2='" + num(px(xb)) + "' y2='" + num(py(yb)) +
           "' " + style + "/>\n";
}

void Svg::polyline(const std::vector<std::pair<double, double>>& pts, const std::string& style) {
  body_ += "<polyline fill='none' points='";
  for (const auto& [x, y] : pts) body_ += num(px(x)) + "," + num(py(y)) + " ";
  body_ += "' " + style + "/>\n";
}

void Svg::text(double x, double y, const std::string& s, const std::string& style) {
  body_ += "<text x='" + num(px(x)) + "' y='" + num(py(y)) + "' " + style + ">" + svg_escape(s) + "</text>\n";
}

std::string Svg::str() const {
  const double w = 2 * margin_ + (x1_ - x0_) * scale_, h = 2 * margin_ + (y1_ - y0_) * scale_;
  return "<svg xmlns='http://www.w3.org/2000/svg' width='" + num(w) + "' height='" + num(h) + "' viewBox='0 0 " +
         num(w) + " " + num(h) + "'>\n<rect width='100%' height='100%' fill='white'/>\n" + body_ + "</svg>\n";
}

void Svg::save(const std::string& path) const {
  std::ofstream out(path);
  if (!(out << str())) throw HostError("cannot write '" + path + "'");
}

void write_line_plot(const std::string& path, const std::string& title, const std::string& x_label,
                     const std::string& y_label, const std::vector<Series>& series) {
  double xmax = 1e-9, ymax = 1e-9;
  for (const auto& s : series) {
    for (double v : s.x) xmax = std::max(xmax, v);
    for (double v : s.y)
      if (std::isfinite(v)) ymax = std::max(ymax, v);
  }
  ymax *= 1.1;
  // A 600 x 240 px plot area; the page maps units 1:1 to pixels, so the data is scaled here.
  const double sx = 600 / xmax, sy = 240 / ymax;
  auto X = [&](double x) { return x * sx; };
  auto Y = [&](double y) { return y * sy; };
  Svg page(-60, -50, 780, 290, 1.0, 10);
  page.line(0, 0, 600, 0, "stroke='black'");
  page.line(0, 0, 0, 240, "stroke='black'");
  for (int k = 0; k <= 4; ++k) {
    page.line(X(xmax * k / 4), 0, X(xmax * k / 4), -5, "stroke='black'");
    page.text(X(xmax * k / 4) - 10, -18, num(xmax * k / 4), "font-size='11'");
    page.line(0, Y(ymax * k / 4), -5, Y(ymax * k / 4), "stroke='black'");
    page.text(-45, Y(ymax * k / 4) - 4, num(ymax * k / 4), "font-size='11'");
  }
  page.text(250, -38, x_label, "font-size='12'");
  page.text(-55, 255, y_label, "font-size='12'");
  page.text(150, 275, title, "font-size='14' font-weight='bold'");
  int row = 0;
  for (const auto& s : series) {
    std::vector<std::pair<double, double>> pts;
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i)
      if (std::isfinite(s.y[i])) pts.push_back({X(s.x[i]), Y(s.y[i])});
    page.polyline(pts, "stroke='" + s.colour + "' stroke-width='2'");
    page.line(620, 230 - 18 * row, 645, 230 - 18 * row, "stroke='" + s.colour + "' stroke-width='3'");
    page.text(650, 226 - 18 * row, s.name, "font-size='12'");
    ++row;
  }
  page.save(path);
}

}  // namespace host
