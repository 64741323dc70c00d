/* minimal.c: the smallest complete use of libdronecine, and the install test.
 *
 *   cc minimal.c $(pkg-config ...) or, with CMake: find_package(dronecine) and link
 *   dronecine::dronecine.
 *
 * It creates a context, loads a scene, asks one question of it, shows what an error looks
 * like, and cleans up. Every dc_ call returns a status; dc_last_error explains a failure. */
#include <stdio.h>

#include <dronecine/dronecine.h>

int main(int argc, char** argv) {
  const char* scene = argc > 1 ? argv[1] : "studio.obj";

  /* Refuse a library built with different struct layouts. */
  if (dc_abi_version() != DC_ABI_VERSION) {
    fprintf(stderr, "libdronecine ABI %d, header %d\n", dc_abi_version(), DC_ABI_VERSION);
    return 1;
  }

  dc_context* ctx = NULL;
  if (dc_context_create(&ctx) != DC_OK) return 1;

  /* Settings always start from their default function; the size field proves it. */
  dc_scene_settings settings = dc_default_scene_settings();
  settings.has_ceiling = 1;
  settings.ceiling_z = 4.0; /* metres, Z up */
  if (dc_scene_load_file(ctx, scene, &settings) != DC_OK) {
    fprintf(stderr, "load failed: %s\n", dc_last_error(ctx));
    dc_context_destroy(ctx);
    return 1;
  }

  dc_scene_info info = {0};
  info.size = sizeof info; /* output structs carry their size too */
  dc_scene_get_info(ctx, &info);
  printf("dronecine %s: %d triangles, bounds z %.2f..%.2f m\n", dc_version_string(), info.triangle_count,
         info.floor_z, info.ceiling_z);

  /* How far is the centre of the room from anything solid? */
  dc_vec3 centre = {(info.bounds_min.x + info.bounds_max.x) / 2, (info.bounds_min.y + info.bounds_max.y) / 2, 1.5};
  double clearance = 0;
  dc_scene_clearance(ctx, centre, &clearance, NULL);
  printf("clearance at the room centre: %.2f m\n", clearance);

  /* Errors are statuses plus a sentence, never a crash: the context stays usable. */
  dc_status s = dc_scene_load_file(ctx, "/no/such/scene.obj", &settings);
  printf("loading a missing file: %s: %s\n", dc_status_name(s), dc_last_error(ctx));

  dc_context_destroy(ctx);
  return clearance > 0 ? 0 : 1;
}
