#pragma once
// An RGB image with the few drawing primitives the host's pictures need, saved as PNG (stb).
#include <cstdint>
#include <string>
#include <vector>

namespace host {

struct Rgb {
  uint8_t r, g, b;
};

class Image {
 public:
  Image(int w, int h, Rgb fill = {0, 0, 0});
  int width() const { return w_; }
  int height() const { return h_; }
  void set(int x, int y, Rgb c);
  Rgb get(int x, int y) const;
  void blend(int x, int y, Rgb c, double alpha);
  void line(double x0, double y0, double x1, double y1, Rgb c, double thickness = 1.0);
  void circle(double cx, double cy, double r, Rgb c, double thickness = 1.5);
  void disc(double cx, double cy, double r, Rgb c, double alpha = 1.0);
  void cross(double cx, double cy, double r, Rgb c, double thickness = 2.0);
  // 5x7 pixel font, upper-case ASCII, digits and punctuation; scale >= 1.
  void text(int x, int y, const std::string& s, Rgb c, int scale = 1);
  // Pastes another image at (x, y).
  void paste(const Image& other, int x, int y);
  // Throws HostError if the file cannot be written.
  void save_png(const std::string& path) const;

 private:
  int w_, h_;
  std::vector<uint8_t> px_;
};

}  // namespace host
