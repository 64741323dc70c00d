#pragma once
// What a drone's shot shows on top of the rendered scene: the requested screen positions,
// the actors' names where they are, the drone's role, mode and plan status, a time code and
// a legend for the symbols. Shared by run's shots, the videos and the contact sheets, so
// every picture of a shoot reads the same.
#include <string>
#include <vector>

#include "image.hpp"
#include "render.hpp"

namespace host {

// One colour per actor and per drone, the same in shots, top views and plots.
Rgb actor_colour(int k);
Rgb drone_colour(int k);

// "00:00:06:12": hours, minutes, seconds and frames at fps.
std::string timecode(double t, double fps);

struct ShotActor {
  std::string name;
  dc_vec3 head{0, 0, 0};
  Rgb colour{0, 0, 0};
};

struct ShotOverlay {
  std::string title;                  // e.g. "master · master drone · framing"
  std::string status;                 // e.g. "plan exact, 2 replans"
  std::string time;                   // time code; empty: none
  std::vector<dc_vec2> wanted;        // requested screen positions, [-1, 1]^2
  std::vector<std::string> wanted_of; // their labels (same length as wanted)
  std::string wanted_legend = "requested screen position";
  std::vector<ShotActor> actors;      // labelled where their heads project
  bool thirds = true;                 // rule-of-thirds guides
  bool legend = true;
};

void draw_overlay(Image& img, const ShotCamera& cam, const ShotOverlay& o);

// Names of the loaded framing library's framings, by index (empty when none is loaded).
std::vector<std::string> framing_names(const Context& ctx);
const char* mode_name(int mode);

// The overlay of a drone's shot from what dc_step returned: its name and role, its mode and
// the framing assigned, the plan status, and the targets it frames (`actors` holds every
// actor; those out.framed names get the requested positions).
ShotOverlay overlay_of(const std::string& drone, const dc_drone_output& out, const std::vector<std::string>& framings,
                       const std::vector<ShotActor>& actors, const std::vector<dc_target_id>& actor_ids);

}  // namespace host
