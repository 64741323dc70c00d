#pragma once
// Drawing with cairo. Vector files (SVG) and overlays on rendered shots share one Pen, so every
// picture gets the same TrueType text (DejaVu Sans through fontconfig, Debian's
// fonts-dejavu-core), the same symbols and the same legend box.
#include <cairo.h>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace host {

struct Rgb {
  uint8_t r, g, b;
};

// c mixed towards white by f in [0, 1] (replans are a lighter shade of their drone's colour).
Rgb lighter(Rgb c, double f);

enum class Anchor { TopLeft, Top, TopRight, Left, Centre, Right, BottomLeft, Bottom, BottomRight };

struct Stroke {
  Rgb colour{0, 0, 0};
  double width = 1.5;  // pixels
  double alpha = 1.0;
  std::vector<double> dash;  // on/off lengths in pixels; empty: solid
};

struct TextStyle {
  double size = 13;  // pixels (the font's em size)
  Rgb colour{0, 0, 0};
  bool bold = false;
  Anchor anchor = Anchor::TopLeft;  // which point of the text's box (x, y) is
  double backdrop = 0;              // alpha of a box behind the text (0: none)
  Rgb backdrop_colour{0, 0, 0};
};

enum class Symbol { Line, Cross, Ring, Disc, Square, Diamond, Triangle, Patch };

struct LegendEntry {
  Symbol symbol = Symbol::Line;
  Stroke stroke;
  std::string label;
};

// A cairo context on a surface; pixel coordinates, y down.
class Pen {
 public:
  explicit Pen(cairo_surface_t* surface);
  ~Pen();
  Pen(const Pen&) = delete;
  Pen& operator=(const Pen&) = delete;
  cairo_t* cr() const { return cr_; }

  void line(double x0, double y0, double x1, double y1, const Stroke& s);
  void polyline(const std::vector<std::pair<double, double>>& pts, const Stroke& s);
  void circle(double x, double y, double r, const Stroke& s);
  void disc(double x, double y, double r, Rgb c, double alpha = 1.0);
  void rect(double x, double y, double w, double h, Rgb fill, double alpha = 1.0);
  void frame(double x, double y, double w, double h, const Stroke& s);
  // A symbol of about `size` pixels centred on (x, y), as a legend shows it.
  void symbol(Symbol k, double x, double y, double size, const Stroke& s);
  // Draws s; returns its box (width, height) in pixels.
  std::pair<double, double> text(double x, double y, const std::string& s, const TextStyle& st);
  std::pair<double, double> measure(const std::string& s, double size, bool bold) const;
  // A framed box listing the entries; (x, y) is its `anchor` corner. dark: for shots.
  // Returns the box (width, height).
  std::pair<double, double> legend(double x, double y, const std::vector<LegendEntry>& entries, Anchor anchor,
                                   double size = 12, bool dark = false);

 private:
  void use(const Stroke& s);
  void font(double size, bool bold) const;
  cairo_t* cr_;
};

// An SVG file drawn with a Pen. finish() writes it; throws HostError if that fails.
class VectorFile {
 public:
  VectorFile(const std::string& path, double width, double height);
  ~VectorFile();
  VectorFile(const VectorFile&) = delete;
  VectorFile& operator=(const VectorFile&) = delete;
  Pen& pen() { return *pen_; }
  double width() const { return w_; }
  double height() const { return h_; }
  void finish();

 private:
  std::string path_;
  double w_, h_;
  cairo_surface_t* surface_;
  Pen* pen_;
  bool finished_ = false;
};

// A round step (1, 2 or 5 times a power of ten) giving at most max_ticks + 1 ticks over span.
double nice_step(double span, int max_ticks = 6);
// The multiples of nice_step(hi - lo) inside [lo, hi].
std::vector<double> nice_ticks(double lo, double hi, int max_ticks = 6);
// A tick value as text with no more decimals than the step needs ("0.5", "12", "0.25").
std::string tick_label(double v, double step);

}  // namespace host
