#pragma once
// The object behind the opaque dc_context*. Each module's session state hangs off it; the
// api/*.cpp files are the only code that sees both the C types and the core.
#include <memory>
#include <string>

#include "dronecine/dronecine.h"
#include "scene/scene.hpp"

struct dc_context {
  // First error since the last dc_last_error (Embree's convention: the first is the cause).
  dc_status first_status = DC_OK;
  std::string first_message;
  std::string returned_message;  // backing store for the pointer dc_last_error hands out

  std::unique_ptr<dronecine::scene::Scene> scene;

  dc_status record(dc_status s, std::string message) {
    if (first_status == DC_OK) {
      first_status = s;
      first_message = std::move(message);
    }
    return s;
  }
};
