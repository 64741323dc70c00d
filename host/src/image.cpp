#include "image.hpp"

#include <algorithm>
#include <cstring>
#include <utility>

#include "command.hpp"

namespace host {

namespace {

cairo_surface_t* make_surface(int w, int h) {
  if (w <= 0 || h <= 0) throw HostError("image size must be positive, got " + std::to_string(w) + "x" + std::to_string(h));
  cairo_surface_t* s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
  if (cairo_surface_status(s) != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(s);
    throw HostError("cannot allocate a " + std::to_string(w) + "x" + std::to_string(h) + " image");
  }
  return s;
}

// RGB24 keeps each pixel as a native-endian 0x00RRGGBB word.
inline uint32_t pack(Rgb c) { return (uint32_t{c.r} << 16) | (uint32_t{c.g} << 8) | c.b; }

}  // namespace

Image::Image(int w, int h, Rgb fill) : w_(w), h_(h), s_(make_surface(w, h)) {
  stride_ = cairo_image_surface_get_stride(s_);
  cairo_surface_flush(s_);
  uint8_t* d = cairo_image_surface_get_data(s_);
  const uint32_t p = pack(fill);
  for (int y = 0; y < h_; ++y) std::fill_n(reinterpret_cast<uint32_t*>(d + static_cast<size_t>(y) * stride_), w_, p);
  cairo_surface_mark_dirty(s_);
}

Image::~Image() {
  if (s_) cairo_surface_destroy(s_);
}

Image::Image(const Image& o) : w_(o.w_), h_(o.h_), stride_(o.stride_), s_(make_surface(o.w_, o.h_)) {
  cairo_surface_flush(o.s_);
  std::memcpy(cairo_image_surface_get_data(s_), cairo_image_surface_get_data(o.s_), static_cast<size_t>(h_) * stride_);
  cairo_surface_mark_dirty(s_);
}

Image::Image(Image&& o) noexcept : w_(o.w_), h_(o.h_), stride_(o.stride_), s_(std::exchange(o.s_, nullptr)) {}

Image& Image::operator=(Image o) noexcept {
  std::swap(w_, o.w_);
  std::swap(h_, o.h_);
  std::swap(stride_, o.stride_);
  std::swap(s_, o.s_);
  return *this;
}

void Image::set(int x, int y, Rgb c) {
  if (x < 0 || y < 0 || x >= w_ || y >= h_) return;
  // The ray caster writes every pixel before any Pen draws, and Pens flush on destruction,
  // so direct writes need no flush/mark_dirty pair per pixel.
  reinterpret_cast<uint32_t*>(cairo_image_surface_get_data(s_) + static_cast<size_t>(y) * stride_)[x] = pack(c);
}

Rgb Image::get(int x, int y) const {
  x = std::clamp(x, 0, w_ - 1);
  y = std::clamp(y, 0, h_ - 1);
  cairo_surface_flush(s_);
  const uint32_t p = reinterpret_cast<const uint32_t*>(cairo_image_surface_get_data(s_) + static_cast<size_t>(y) * stride_)[x];
  return {static_cast<uint8_t>(p >> 16), static_cast<uint8_t>(p >> 8), static_cast<uint8_t>(p)};
}

void Image::paste(const Image& o, int x, int y) {
  cairo_t* cr = cairo_create(surface());
  cairo_set_source_surface(cr, o.surface(), x, y);
  cairo_paint(cr);
  cairo_destroy(cr);
}

const uint8_t* Image::data() const {
  cairo_surface_flush(s_);
  return cairo_image_surface_get_data(s_);
}

void Image::save_png(const std::string& path) const {
  const cairo_status_t st = cairo_surface_write_to_png(s_, path.c_str());
  if (st != CAIRO_STATUS_SUCCESS) throw HostError("cannot write PNG '" + path + "': " + cairo_status_to_string(st));
}

}  // namespace host
