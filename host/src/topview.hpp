#pragma once
// A top view of the loaded scene as SVG (cairo): world X right, Y up, axes in metres with
// round ticks, a scale bar and a legend beside the map. Under the drawing lies one raster
// image (a few hundred kB at most, however big the roadmap): the static geometry seen from
// above, darker where taller, and the roadmap's free-space coverage in blue, optionally with
// its graph. Callers add paths and marks, then finish().
#include <memory>
#include <string>
#include <vector>

#include "command.hpp"
#include "draw.hpp"

namespace host {

struct TopViewOptions {
  bool roadmap = true;  // the roadmap's coverage in the underlay
  bool graph = false;   // and its portal graph
};

class TopView {
 public:
  TopView(const Context& ctx, const std::string& path, const std::string& title, TopViewOptions o = {});
  Pen& pen() { return file_->pen(); }
  // A line of smaller text under the title.
  void subtitle(const std::string& text);
  double px(double x) const { return left_ + (x - x0_) * scale_; }
  double py(double y) const { return top_ + (y1_ - y) * scale_; }
  double metres(double m) const { return m * scale_; }

  void path(const std::vector<dc_vec3>& pts, const Stroke& s);
  void mark(Symbol k, const dc_vec3& p, const Stroke& s, double size_px = 12);
  void label(const dc_vec3& p, const std::string& text, Rgb colour, Anchor a = Anchor::BottomLeft);
  // A circle of r metres.
  void ring(const dc_vec3& c, double r, const Stroke& s);
  // Adds a legend line (once per label).
  void legend(Symbol k, const Stroke& s, const std::string& label);
  // Axes, scale bar and legend; writes the file (HostError if it cannot).
  void finish();

 private:
  void underlay(const Context& ctx, const TopViewOptions& o, double floor_z, double top_z);
  double x0_, y0_, x1_, y1_, scale_, left_ = 64, top_ = 52;
  double w_ = 0, h_ = 0;
  std::unique_ptr<VectorFile> file_;
  std::vector<LegendEntry> legend_;
};

}  // namespace host
