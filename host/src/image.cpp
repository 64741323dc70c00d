#include "image.hpp"

#include <stb_image_write.h>

#include <algorithm>
#include <cctype>
#include <cmath>

#include "command.hpp"

namespace host {

Image::Image(int w, int h, Rgb fill) : w_(w), h_(h), px_(static_cast<size_t>(w) * h * 3) {
  for (int i = 0; i < w * h; ++i) {
    px_[3 * i] = fill.r;
    px_[3 * i + 1] = fill.g;
    px_[3 * i + 2] = fill.b;
  }
}

void Image::set(int x, int y, Rgb c) {
  if (x < 0 || y < 0 || x >= w_ || y >= h_) return;
  uint8_t* p = &px_[(static_cast<size_t>(y) * w_ + x) * 3];
  p[0] = c.r; p[1] = c.g; p[2] = c.b;
}

Rgb Image::get(int x, int y) const {
  const uint8_t* p = &px_[(static_cast<size_t>(std::clamp(y, 0, h_ - 1)) * w_ + std::clamp(x, 0, w_ - 1)) * 3];
  return {p[0], p[1], p[2]};
}

void Image::blend(int x, int y, Rgb c, double a) {
  if (x < 0 || y < 0 || x >= w_ || y >= h_) return;
  a = std::clamp(a, 0.0, 1.0);
  const Rgb o = get(x, y);
  set(x, y, {static_cast<uint8_t>(o.r + (c.r - o.r) * a), static_cast<uint8_t>(o.g + (c.g - o.g) * a),
             static_cast<uint8_t>(o.b + (c.b - o.b) * a)});
}

void Image::line(double x0, double y0, double x1, double y1, Rgb c, double t) {
  const double len = std::hypot(x1 - x0, y1 - y0);
  const int steps = std::max(1, static_cast<int>(len * 2));
  const int r = static_cast<int>(std::ceil(t / 2));
  for (int i = 0; i <= steps; ++i) {
    const double x = x0 + (x1 - x0) * i / steps, y = y0 + (y1 - y0) * i / steps;
    for (int dy = -r; dy <= r; ++dy)
      for (int dx = -r; dx <= r; ++dx)
        if (dx * dx + dy * dy <= (t / 2 + 0.5) * (t / 2 + 0.5)) set(static_cast<int>(x) + dx, static_cast<int>(y) + dy, c);
  }
}

void Image::circle(double cx, double cy, double r, Rgb c, double t) {
  const int n = std::max(16, static_cast<int>(r * 6));
  for (int i = 0; i < n; ++i) {
    const double a0 = 2 * M_PI * i / n, a1 = 2 * M_PI * (i + 1) / n;
    line(cx + r * std::cos(a0), cy + r * std::sin(a0), cx + r * std::cos(a1), cy + r * std::sin(a1), c, t);
  }
}

void Image::disc(double cx, double cy, double r, Rgb c, double alpha) {
  for (int y = static_cast<int>(cy - r); y <= static_cast<int>(cy + r) + 1; ++y)
    for (int x = static_cast<int>(cx - r); x <= static_cast<int>(cx + r) + 1; ++x)
      if ((x - cx) * (x - cx) + (y - cy) * (y - cy) <= r * r) blend(x, y, c, alpha);
}

void Image::cross(double cx, double cy, double r, Rgb c, double t) {
  line(cx - r, cy, cx + r, cy, c, t);
  line(cx, cy - r, cx, cy + r, c, t);
}

namespace {
// 5x7 glyphs, one byte per row (low 5 bits), for ' '..'Z'.
const uint8_t kFont[59][7] = {
    {0, 0, 0, 0, 0, 0, 0},          {4, 4, 4, 4, 4, 0, 4},        {10, 10, 0, 0, 0, 0, 0},
    {10, 31, 10, 10, 31, 10, 0},    {4, 15, 20, 14, 5, 30, 4},    {24, 25, 2, 4, 8, 19, 3},
    {12, 18, 20, 8, 21, 18, 13},    {4, 4, 0, 0, 0, 0, 0},        {2, 4, 8, 8, 8, 4, 2},
    {8, 4, 2, 2, 2, 4, 8},          {0, 4, 21, 14, 21, 4, 0},     {0, 4, 4, 31, 4, 4, 0},
    {0, 0, 0, 0, 12, 4, 8},         {0, 0, 0, 31, 0, 0, 0},       {0, 0, 0, 0, 0, 12, 12},
    {0, 1, 2, 4, 8, 16, 0},         {14, 17, 19, 21, 25, 17, 14}, {4, 12, 4, 4, 4, 4, 14},
    {14, 17, 1, 2, 4, 8, 31},       {31, 2, 4, 2, 1, 17, 14},     {2, 6, 10, 18, 31, 2, 2},
    {31, 16, 30, 1, 1, 17, 14},     {6, 8, 16, 30, 17, 17, 14},   {31, 1, 2, 4, 8, 8, 8},
    {14, 17, 17, 14, 17, 17, 14},   {14, 17, 17, 15, 1, 2, 12},   {0, 12, 12, 0, 12, 12, 0},
    {0, 12, 12, 0, 12, 4, 8},       {2, 4, 8, 16, 8, 4, 2},       {0, 0, 31, 0, 31, 0, 0},
    {8, 4, 2, 1, 2, 4, 8},          {14, 17, 1, 2, 4, 0, 4},      {14, 17, 1, 13, 21, 21, 14},
    {14, 17, 17, 17, 31, 17, 17},   {30, 17, 17, 30, 17, 17, 30}, {14, 17, 16, 16, 16, 17, 14},
    {28, 18, 17, 17, 17, 18, 28},   {31, 16, 16, 30, 16, 16, 31}, {31, 16, 16, 30, 16, 16, 16},
    {14, 17, 16, 23, 17, 17, 15},   {17, 17, 17, 31, 17, 17, 17}, {14, 4, 4, 4, 4, 4, 14},
    {7, 2, 2, 2, 2, 18, 12},        {17, 18, 20, 24, 20, 18, 17}, {16, 16, 16, 16, 16, 16, 31},
    {17, 27, 21, 21, 17, 17, 17},   {17, 17, 25, 21, 19, 17, 17}, {14, 17, 17, 17, 17, 17, 14},
    {30, 17, 17, 30, 16, 16, 16},   {14, 17, 17, 17, 21, 18, 13}, {30, 17, 17, 30, 20, 18, 17},
    {15, 16, 16, 14, 1, 1, 30},     {31, 4, 4, 4, 4, 4, 4},       {17, 17, 17, 17, 17, 17, 14},
    {17, 17, 17, 17, 17, 10, 4},    {17, 17, 17, 21, 21, 21, 10}, {17, 17, 10, 4, 10, 17, 17},
    {17, 17, 10, 4, 4, 4, 4},       {31, 1, 2, 4, 8, 16, 31}};
}  // namespace

void Image::text(int x, int y, const std::string& s, Rgb c, int scale) {
  int cx = x;
  for (char ch : s) {
    int code = std::toupper(static_cast<unsigned char>(ch));
    if (code == '_') code = '-';
    if (code < ' ' || code > 'Z') code = '?';
    const uint8_t* g = kFont[code - ' '];
    for (int row = 0; row < 7; ++row)
      for (int col = 0; col < 5; ++col)
        if (g[row] >> (4 - col) & 1)
          for (int sy = 0; sy < scale; ++sy)
            for (int sx = 0; sx < scale; ++sx) set(cx + col * scale + sx, y + row * scale + sy, c);
    cx += 6 * scale;
  }
}

void Image::paste(const Image& o, int x, int y) {
  for (int j = 0; j < o.h_; ++j)
    for (int i = 0; i < o.w_; ++i) set(x + i, y + j, o.get(i, j));
}

void Image::save_png(const std::string& path) const {
  if (!stbi_write_png(path.c_str(), w_, h_, 3, px_.data(), w_ * 3))
    throw HostError("cannot write PNG '" + path + "'");
}

}  // namespace host
