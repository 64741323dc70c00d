#pragma once
// A small SVG writer for top views (world X right, world Y up on the page) and line plots.
// Coordinates given to Svg are world metres; styles are raw SVG attribute strings.
#include <string>
#include <utility>
#include <vector>

namespace host {

class Svg {
 public:
  // The world rectangle [x0, x1] x [y0, y1] drawn at px_per_m pixels per metre with a margin.
  Svg(double x0, double y0, double x1, double y1, double px_per_m, double margin_px = 20);

  void rect(double x0, double y0, double x1, double y1, const std::string& style);
  void circle(double x, double y, double r, const std::string& style);
  void line(double xa, double ya, double xb, double yb, const std::string& style);
  void polyline(const std::vector<std::pair<double, double>>& pts, const std::string& style);
  void text(double x, double y, const std::string& s, const std::string& style = "font-size='12'");
  std::string str() const;
  // Throws HostError if the file cannot be written.
  void save(const std::string& path) const;

 private:
  double px(double x) const { return margin_ + (x - x0_) * scale_; }
  double py(double y) const { return margin_ + (y1_ - y) * scale_; }
  double x0_, y0_, x1_, y1_, scale_, margin_;
  std::string body_;
};

struct Series {
  std::string name;
  std::string colour;  // SVG colour
  std::vector<double> x, y;
};

// A line chart with axes, ticks and a legend, e.g. framing error along a path.
void write_line_plot(const std::string& path, const std::string& title, const std::string& x_label,
                     const std::string& y_label, const std::vector<Series>& series);

// XML-escapes text for SVG.
std::string svg_escape(const std::string& s);

}  // namespace host
