#include "render.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace host {

namespace {

struct Basis {
  dc_vec3 fwd, right, up;
};

Basis basis(const ShotCamera& c) {
  const double cy = std::cos(c.yaw), sy = std::sin(c.yaw), ct = std::cos(c.tilt), st = std::sin(c.tilt);
  Basis b;
  b.fwd = {-sy * ct, cy * ct, st};
  b.right = {cy, sy, 0};
  // up = right x fwd
  b.up = {b.right.y * b.fwd.z - b.right.z * b.fwd.y, b.right.z * b.fwd.x - b.right.x * b.fwd.z,
          b.right.x * b.fwd.y - b.right.y * b.fwd.x};
  return b;
}

double dot(const dc_vec3& a, const dc_vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

Rgb shade(const dc_ray_hit& h, const dc_vec3& dir) {
  if (!h.hit) {
    const double t = std::clamp(0.5 + 0.5 * dir.z, 0.0, 1.0);  // sky gradient
    return {static_cast<uint8_t>(170 + 40 * t), static_cast<uint8_t>(190 + 40 * t), 235};
  }
  double base[3];
  if (h.kind == DC_HIT_OBSTACLE) {
    base[0] = 235; base[1] = 120; base[2] = 40;  // dynamic obstacles stand out in orange
  } else if (h.normal.z > 0.9 && h.point.z < 0.05) {
    const bool dark = (static_cast<int>(std::floor(h.point.x)) + static_cast<int>(std::floor(h.point.y))) & 1;
    const double v = dark ? 150 : 185;  // 1 m floor checker gives scale
    base[0] = v; base[1] = v * 0.97; base[2] = v * 0.9;
  } else {
    base[0] = 200; base[1] = 205; base[2] = 215;
  }
  const dc_vec3 light{0.35, -0.45, 0.82};
  const double ln = std::sqrt(dot(light, light));
  const double diffuse = std::max(0.0, dot(h.normal, light) / ln);
  const double facing = std::abs(dot(h.normal, dir));
  const double k = 0.35 + 0.5 * diffuse + 0.15 * facing;
  const double fog = std::clamp((h.distance - 15.0) / 60.0, 0.0, 0.6);
  Rgb out;
  const double sky[3] = {190, 205, 230};
  uint8_t* o = &out.r;
  for (int i = 0; i < 3; ++i) o[i] = static_cast<uint8_t>(std::clamp(base[i] * k * (1 - fog) + sky[i] * fog, 0.0, 255.0));
  return out;
}

double ray_sphere(const dc_vec3& o, const dc_vec3& d, const dc_vec3& c, double r) {
  const dc_vec3 oc{o.x - c.x, o.y - c.y, o.z - c.z};
  const double b = dot(oc, d), cc = dot(oc, oc) - r * r, disc = b * b - cc;
  if (disc < 0) return INFINITY;
  const double t = -b - std::sqrt(disc);
  return t > 0 ? t : INFINITY;
}

// Vertical capsule between z0 and z1 about (c.x, c.y) of radius r.
double ray_capsule(const dc_vec3& o, const dc_vec3& d, const dc_vec3& c, double z0, double z1, double r) {
  double best = std::min(ray_sphere(o, d, {c.x, c.y, z0}, r), ray_sphere(o, d, {c.x, c.y, z1}, r));
  const double a = d.x * d.x + d.y * d.y;
  if (a > 1e-12) {
    const double ox = o.x - c.x, oy = o.y - c.y, b = ox * d.x + oy * d.y, cc = ox * ox + oy * oy - r * r;
    const double disc = b * b - a * cc;
    if (disc >= 0) {
      const double t = (-b - std::sqrt(disc)) / a, z = o.z + t * d.z;
      if (t > 0 && z >= z0 && z <= z1) best = std::min(best, t);
    }
  }
  return best;
}

// Nearest prop along the ray and its shade, if nearer than max_t.
bool shade_props(const std::vector<Prop>& props, const dc_vec3& o, const dc_vec3& d, double max_t, Rgb& out) {
  double best = max_t;
  const Prop* hit = nullptr;
  bool head = false;
  for (const auto& p : props) {
    if (p.kind == Prop::Drone) {
      const double t = ray_sphere(o, d, p.head, 0.3);
      if (t < best) { best = t; hit = &p; head = true; }
      continue;
    }
    const double th = ray_sphere(o, d, p.head, 0.13);
    if (th < best) { best = th; hit = &p; head = true; }
    const double tb = ray_capsule(o, d, p.head, p.floor_z + 0.2, p.head.z - 0.35, 0.2);
    if (tb < best) { best = tb; hit = &p; head = false; }
  }
  if (!hit) return false;
  const double shade = 0.55 + 0.45 * std::clamp(-d.z * 0.3 + 0.7, 0.0, 1.0);
  const Rgb base = head && hit->kind == Prop::Person ? Rgb{225, 190, 160} : hit->colour;
  out = {static_cast<uint8_t>(base.r * shade), static_cast<uint8_t>(base.g * shade), static_cast<uint8_t>(base.b * shade)};
  return true;
}

}  // namespace

void look_at(ShotCamera& cam, const dc_vec3& from, const dc_vec3& to) {
  const double dx = to.x - from.x, dy = to.y - from.y, dz = to.z - from.z;
  cam.position = from;
  cam.yaw = std::atan2(-dx, dy);
  cam.tilt = std::atan2(dz, std::hypot(dx, dy));
}

dc_vec2 screen_to_pixel(const ShotCamera& cam, double sx, double sy) {
  return {(sx + 1) * 0.5 * cam.width, (1 - sy) * 0.5 * cam.height};
}

std::optional<dc_vec2> project(const ShotCamera& cam, const dc_vec3& p) {
  const Basis b = basis(cam);
  const dc_vec3 v{p.x - cam.position.x, p.y - cam.position.y, p.z - cam.position.z};
  const double depth = dot(v, b.fwd);
  if (depth <= 1e-6) return std::nullopt;
  const double th = std::tan(cam.fov_deg * M_PI / 360.0);
  const double aspect = static_cast<double>(cam.width) / cam.height;
  return screen_to_pixel(cam, dot(v, b.right) / depth / th, dot(v, b.up) / depth / (th / aspect));
}

Image render(const Context& ctx, const ShotCamera& cam, const std::vector<Prop>& props) {
  if (cam.width <= 0 || cam.height <= 0 || cam.width > 8192 || cam.height > 8192)
    throw HostError("image size must be within 1..8192 pixels, got " + std::to_string(cam.width) + "x" +
                    std::to_string(cam.height));
  if (!(cam.fov_deg > 1 && cam.fov_deg < 179)) throw HostError("--fov must be within (1, 179) degrees");
  const Basis b = basis(cam);
  const double th = std::tan(cam.fov_deg * M_PI / 360.0);
  const double aspect = static_cast<double>(cam.width) / cam.height;
  Image img(cam.width, cam.height);
  std::vector<dc_vec3> origins(cam.width, cam.position), dirs(cam.width);
  std::vector<dc_ray_hit> hits(cam.width);
  for (int y = 0; y < cam.height; ++y) {
    const double sy = (1 - 2 * (y + 0.5) / cam.height) * th / aspect;
    for (int x = 0; x < cam.width; ++x) {
      const double sx = (2 * (x + 0.5) / cam.width - 1) * th;
      dc_vec3 d{b.fwd.x + sx * b.right.x + sy * b.up.x, b.fwd.y + sx * b.right.y + sy * b.up.y,
                b.fwd.z + sx * b.right.z + sy * b.up.z};
      const double n = std::sqrt(dot(d, d));
      dirs[x] = {d.x / n, d.y / n, d.z / n};
    }
    ctx.check(dc_scene_raycast(ctx.get(), origins.data(), dirs.data(), cam.width, 1e4, hits.data()), "ray casting");
    for (int x = 0; x < cam.width; ++x) {
      Rgb c;
      if (!props.empty() && shade_props(props, cam.position, dirs[x], hits[x].hit ? hits[x].distance : INFINITY, c))
        img.set(x, y, c);
      else
        img.set(x, y, shade(hits[x], dirs[x]));
    }
  }
  return img;
}

}  // namespace host
