#pragma once
// The object behind the opaque dc_context*. Each module's session state hangs off it; the
// api/*.cpp files are the only code that sees both the C types and the core.
#include <memory>
#include <string>

#include "dronecine/dronecine.h"
#include "scene/scene.hpp"
#include "director/director.hpp"
#include <vector>
#include "control/controller_cache.hpp"
#include "trajectory/session.hpp"
#include "plan/session.hpp"
#include "api/roadmap_buffers.hpp"

struct dc_context {
  // First error since the last dc_last_error (Embree's convention: the first is the cause).
  dc_status first_status = DC_OK;
  std::string first_message;
  std::string returned_message;  // backing store for the pointer dc_last_error hands out

  std::unique_ptr<dronecine::scene::Scene> scene;
  dronecine::trajectory::Session trajectory;      // trajectories and followers (api_trajectory.cpp)
  dronecine::control::ControllerCache controller;  // gains for dc_controller_step
  dronecine::plan::Session roadmap;                // roadmap, tags, last plans (api_roadmap.cpp)
  dronecine::api::RoadmapBuffers roadmap_out;      // C copies of the last plans

  dronecine::director::Director director;          // drones, targets, dc_step (api_director.cpp)
  std::vector<dc_drone_output> step_results;       // backing store of dc_step_results
  std::vector<dc_vec3> path_buffer;                // backing store of dc_drone_get_path

  dc_status record(dc_status s, std::string message) {
    if (first_status == DC_OK) {
      first_status = s;
      first_message = std::move(message);
    }
    return s;
  }
};
