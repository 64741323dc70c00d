#pragma once
// An RGB image the ray caster fills pixel by pixel and a Pen (draw.hpp) draws on: a cairo
// image surface (CAIRO_FORMAT_RGB24), saved as PNG or handed to ffmpeg as raw bgr0 frames.
#include <cairo.h>

#include <cstdint>
#include <string>

#include "draw.hpp"

namespace host {

class Image {
 public:
  Image(int w, int h, Rgb fill = {0, 0, 0});
  ~Image();
  Image(const Image& o);
  Image(Image&& o) noexcept;
  Image& operator=(Image o) noexcept;
  int width() const { return w_; }
  int height() const { return h_; }
  void set(int x, int y, Rgb c);
  Rgb get(int x, int y) const;
  // Pastes another image at (x, y).
  void paste(const Image& other, int x, int y);
  // Throws HostError if the file cannot be written.
  void save_png(const std::string& path) const;
  // For a Pen; tells cairo the pixels set() wrote are there.
  cairo_surface_t* surface() const {
    cairo_surface_mark_dirty(s_);
    return s_;
  }
  // Rows of width() pixels, 4 bytes each in memory order B, G, R, unused (ffmpeg's bgr0).
  const uint8_t* data() const;
  int stride() const { return stride_; }

 private:
  int w_, h_, stride_;
  cairo_surface_t* s_;
};

}  // namespace host
