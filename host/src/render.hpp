#pragma once
// Ray-cast rendering of the scene through the public C header (dc_scene_raycast).
// Camera convention (the plugin's): yaw 0 looks along +Y, positive yaw turns left
// (counter-clockwise from above), positive tilt looks up, roll is always 0.
#include <optional>
#include <vector>

#include "command.hpp"
#include "image.hpp"

namespace host {

struct ShotCamera {
  dc_vec3 position{0, 0, 0};
  double yaw = 0;    // radians
  double tilt = 0;   // radians
  double fov_deg = 90;  // horizontal
  int width = 640;
  int height = 360;
};

// Things the static scene does not hold but a shot should show: actors (a body capsule
// under a head sphere) and drones (small spheres), drawn host-side with depth against the scene.
struct Prop {
  enum Kind { Person = 0, Drone = 1 } kind = Person;
  dc_vec3 head{0, 0, 0};  // person: head centre; drone: its centre
  double floor_z = 0;     // person: feet level
  Rgb colour{60, 90, 200};
};

// Yaw and tilt that look from `from` at `to`.
void look_at(ShotCamera& cam, const dc_vec3& from, const dc_vec3& to);
// Pixel of a world point, or nothing when it is behind the camera.
std::optional<dc_vec2> project(const ShotCamera& cam, const dc_vec3& p);
// Screen coords in [-1,1]^2 (x right, y up) to pixel.
dc_vec2 screen_to_pixel(const ShotCamera& cam, double sx, double sy);
Image render(const Context& ctx, const ShotCamera& cam, const std::vector<Prop>& props = {});

}  // namespace host
