/* minimal.c: the smallest complete use of libdronecine, and the install test.
 *
 *   With CMake: find_package(dronecine) and link dronecine::dronecine (tests/install does).
 *   With pkg-config: cc minimal.c $(pkg-config --cflags --libs dronecine) -lm (sqrt is libm's).
 *   Usage: minimal path/to/scene.obj (default: studio.obj, shipped in samples/scenes/)
 *
 * It walks the header's user path once: create a context, load a scene, build the roadmap,
 * add two actors and a drone, ask for a framing ("A on the left third, B on the right"),
 * then step frame after frame and print where the drone is told to go. Every dc_ call
 * returns a status; dc_last_error explains a failure, and the context stays usable. */
#include <math.h>
#include <stdio.h>

#include <dronecine/dronecine.h>

/* Every call is checked: on failure, say which call and why, then stop. */
#define CHECK(call)                                                                   \
  do {                                                                                \
    dc_status s_ = (call);                                                            \
    if (s_ != DC_OK) {                                                                \
      fprintf(stderr, "%s failed: %s: %s\n", #call, dc_status_name(s_), dc_last_error(ctx)); \
      dc_context_destroy(ctx);                                                        \
      return 1;                                                                       \
    }                                                                                 \
  } while (0)

static double distance(dc_vec3 a, dc_vec3 b) {
  return sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) + (a.z - b.z) * (a.z - b.z));
}

int main(int argc, char** argv) {
  const char* scene = argc > 1 ? argv[1] : "studio.obj";

  /* 1. Lifecycle. Refuse a library built from a different header. */
  if (dc_abi_version() != DC_ABI_VERSION) {
    fprintf(stderr, "libdronecine ABI %d, header %d\n", dc_abi_version(), DC_ABI_VERSION);
    return 1;
  }
  dc_context* ctx = NULL;
  if (dc_context_create(&ctx) != DC_OK) return 1;

  /* 2. Scene and roadmap. Settings always start from their default function (it sets
   * `size`); output structs get `size` from the caller. */
  dc_scene_settings settings = dc_default_scene_settings();
  settings.has_floor = 1;
  settings.floor_z = 0.0; /* metres, Z up */
  CHECK(dc_scene_load_file(ctx, scene, &settings));
  dc_scene_info info = {0};
  info.size = sizeof info;
  CHECK(dc_scene_get_info(ctx, &info));
  printf("dronecine %s: %d triangles, flight volume z %.2f..%.2f m\n", dc_version_string(), info.triangle_count,
         info.floor_z, info.ceiling_z);

  /* Errors are a status plus a sentence, never a crash. */
  dc_status missing = dc_scene_load_file(ctx, "/no/such/scene.obj", &settings);
  printf("loading a missing file: %s: %s\n", dc_status_name(missing), dc_last_error(ctx));

  dc_roadmap_settings rs = dc_default_roadmap_settings();
  CHECK(dc_roadmap_build(ctx, &rs, NULL /* no cache file */, NULL /* no progress */, NULL));
  dc_roadmap_stats stats = {0};
  stats.size = sizeof stats;
  CHECK(dc_roadmap_get_stats(ctx, &stats));
  printf("roadmap: %d spheres, %d portals\n", stats.sphere_count, stats.node_count);

  /* 3. Targets (the actors' heads) and a drone with the default AR.Drone-like settings. */
  dc_target_id a = DC_NULL_ID, b = DC_NULL_ID;
  const dc_vec3 zero = {0, 0, 0};
  const dc_vec3 head_a = {6, 7, 1.6}, head_b = {8, 7, 1.6};
  CHECK(dc_target_add(ctx, head_a, 0.0, &a));
  CHECK(dc_target_add(ctx, head_b, 0.0, &b));
  const dc_drone_settings ds = dc_default_drone_settings();
  dc_drone_state state = {{7, 1.2, 1.4}, {0, 0, 0}, 0, 0, 0, 0};
  dc_drone_id drone = DC_NULL_ID;
  CHECK(dc_drone_add(ctx, &ds, &state, &drone));

  /* 4. The request: both actors framed, A on the left third, B on the right third. */
  dc_view_request view = dc_default_view_request();
  view.target_count = 2;
  view.targets[0] = a;
  view.targets[1] = b;
  CHECK(dc_drone_request_framing(ctx, drone, &view));

  /* 5. The frame loop. A real host sends out->command to the drone and reads its state back
   * from a tracker; here the drone is assumed to track its goal exactly. */
  const double dt = 1.0 / 30.0;
  const dc_drone_output* out = NULL;
  for (int frame = 0; frame < 30 * 30; ++frame) {
    CHECK(dc_target_set_pose(ctx, a, head_a, 0.0, zero)); /* the actors stand still */
    CHECK(dc_target_set_pose(ctx, b, head_b, 0.0, zero));
    dc_tracked_drone tracked = {drone, state, 0.0};
    CHECK(dc_step(ctx, dt, &tracked, 1));
    int32_t count = 0;
    CHECK(dc_step_results(ctx, &out, &count)); /* valid until the next dc_step */
    if (count != 1) {
      fprintf(stderr, "expected one drone output, got %d\n", count);
      dc_context_destroy(ctx);
      return 1;
    }
    if (out->plan_status != DC_PLAN_EXACT && out->plan_status != DC_PLAN_APPROXIMATE) {
      fprintf(stderr, "planning failed: %s\n", dc_plan_status_name(out->plan_status));
      dc_context_destroy(ctx);
      return 1;
    }
    if (frame % 60 == 0)
      printf("t=%5.2f s  goal (%.2f, %.2f, %.2f) m  yaw %.2f rad  progress %.2f\n", frame * dt, out->goal.x,
             out->goal.y, out->goal.z, out->goal_yaw, out->progress);
    state.position = out->goal;
    state.velocity = out->goal_velocity;
    state.yaw = out->goal_yaw;
    if (out->progress >= 1.0 && distance(out->goal, out->viewpoint) < 0.05) break;
  }

  const double left = distance(state.position, out->viewpoint);
  printf("viewpoint (%.2f, %.2f, %.2f) m; drone at (%.2f, %.2f, %.2f) m, %.3f m away, framing error %.3f\n",
         out->viewpoint.x, out->viewpoint.y, out->viewpoint.z, state.position.x, state.position.y, state.position.z,
         left, out->orientation_residual);
  const int arrived = left < 0.25;
  printf(arrived ? "the drone reached its viewpoint\n" : "the drone did not reach its viewpoint\n");

  CHECK(dc_drone_remove(ctx, drone));
  dc_context_destroy(ctx);
  return arrived ? 0 : 1;
}
