// Scene files through dc_scene_load_file (assimp + the plugin's checks). The first byte picks
// the format: OBJ or glTF (text) or GLB. PLY is not fuzzed in-process: assimp aborts on some
// malformed PLY files by design of its asserts, so the host imports scenes in a child process
// (host/src/scene_probe.cpp) and the plugin documents the hazard.
// Invariants: a rejection is a scene/format/IO status with a sentence and the context still
// works; an accepted scene has finite bounds within kMaxCoordinate and answers queries.
#include <cmath>

#include "dronecine/dronecine.h"
#include "harness.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  static const char* exts[3] = {".obj", ".gltf", ".glb"};
  const char* ext = exts[data[0] % 3];
  const std::string path = fuzz::write_scratch(data + 1, size - 1, ext);
  dc_context* ctx = nullptr;
  FUZZ_CHECK(dc_context_create(&ctx) == DC_OK, "dc_context_create");
  dc_scene_settings s = dc_default_scene_settings();
  s.up_axis = ext[1] == 'o' ? DC_UP_Z : DC_UP_Y;
  const dc_status st = dc_scene_load_file(ctx, path.c_str(), &s);
  if (st != DC_OK) {
    FUZZ_CHECK(st == DC_ERROR_BAD_SCENE || st == DC_ERROR_BAD_FORMAT || st == DC_ERROR_IO || st == DC_ERROR_INVALID_ARGUMENT,
               "status %s for a bad scene: %s", dc_status_name(st), dc_last_error(ctx));
    FUZZ_CHECK(dc_last_error(ctx)[0] != '\0', "rejected without a sentence");
  } else {
    dc_scene_info info{};
    info.size = sizeof info;
    FUZZ_CHECK(dc_scene_get_info(ctx, &info) == DC_OK, "info of a loaded scene");
    for (double v : {info.bounds_min.x, info.bounds_min.y, info.bounds_min.z, info.bounds_max.x, info.bounds_max.y, info.bounds_max.z})
      FUZZ_CHECK(std::isfinite(v) && std::abs(v) <= 1e6 + 1, "bounds coordinate %g", v);
    double d = 0;
    const dc_vec3 mid{0.5 * (info.bounds_min.x + info.bounds_max.x), 0.5 * (info.bounds_min.y + info.bounds_max.y),
                      0.5 * (info.bounds_min.z + info.bounds_max.z)};
    FUZZ_CHECK(dc_scene_clearance(ctx, mid, &d, nullptr) == DC_OK && d >= 0, "clearance in a loaded scene: %s", dc_last_error(ctx));
  }
  dc_context_destroy(ctx);
  return 0;
}
