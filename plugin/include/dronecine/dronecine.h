/* dronecine.h: the whole public interface of libdronecine, a flat C ABI.
 *
 * Read it top to bottom: it follows an engine's path through the library.
 *   1. lifecycle and errors      dc_context_create, dc_last_error
 *   2. scene and roadmap         dc_scene_load_file, dc_obstacle_add, dc_roadmap_build
 *   3. targets and drones        dc_target_add, dc_target_set_pose, dc_drone_add
 *   4. requests                  dc_drone_request_framing / _sketch / _hold, dc_drone_make_master
 *   5. the frame                 dc_step, then dc_step_results
 *   6. framing library and coordination statistics
 * After the TOOLKIT banner come the building blocks the director is made of (camera model,
 * Drone Toric Space, orientation, framing evaluation, manipulators, planners, trajectories,
 * follower, controller). An engine does not need them to fly drones; they are public so
 * tools and research code can use one piece at a time. samples/minimal.c walks part 1-5.
 *
 * Conventions (docs/conventions.md):
 * - Units: metres, seconds, radians unless a name ends in _deg. World frame: right-handed,
 *   Z up. A camera with yaw 0 and tilt 0 looks along +Y, +X is screen right; yaw is about
 *   +Z, positive turns left (counter-clockwise seen from above).
 * - Engine frames (dc_up_axis converts meshes; the C# wrapper's UnityFrame converts poses):
 *   glTF/Godot (right-handed, Y up, -Z forward): p = (x, -z, y). Unity (left-handed, Y up,
 *   +Z forward): p = (x, z, y), and dronecine yaw = -(Unity yaw about +Y), so a Unity yaw of
 *   +90 degrees (facing Unity +x) is dronecine yaw -pi/2 (facing +X); Unity pitch > 0 looks
 *   down, dronecine tilt > 0 looks up.
 * - Every call returns dc_status (DC_OK = 0). On failure dc_last_error(ctx) holds a sentence
 *   naming the bad argument and its value. No exception ever crosses this boundary, and the
 *   context stays usable after any error.
 * - `size` fields: a field named `size` is always the struct's byte size, never anything
 *   else. Every struct with one carries sizeof(struct) in it whenever it crosses this
 *   boundary, in either direction, and the library checks it before reading or writing the
 *   struct: structs passed in come from their dc_default_*() function, which sets it; structs
 *   the library fills (*_info, *_stats, *_result) get it from the caller
 *   (dc_scene_info info = {0}; info.size = sizeof info;). Any other value is
 *   DC_ERROR_BAD_SETTINGS with a sentence naming the struct. So a library whose struct grew
 *   never reads or writes past the end of an older caller's.
 * - Ids ({index, generation}) are small values with a generation: a stale id is an error,
 *   never another object. index is 1-based, so an all-zero id (DC_NULL_ID) is "none" and no
 *   call ever hands it out for a live object. dc_*_is_valid says whether an id is live.
 * - Threading: one context is used by one thread at a time; different contexts are independent.
 *   Each context plans on its own worker threads (dc_director_settings); callbacks and
 *   results only ever reach the caller on its own thread, inside the calls it makes.
 * - Memory: whatever the library hands out (pointers to arrays, strings) stays owned by the
 *   library and is valid until the next mutating call on the same context, unless a
 *   declaration says otherwise. Callers never free it.
 */
#ifndef DRONECINE_H
#define DRONECINE_H

#include <stddef.h>
#include <stdint.h>

#if defined(_WIN32)
#  if defined(DC_BUILDING_LIBRARY)
#    define DC_API __declspec(dllexport)
#  else
#    define DC_API __declspec(dllimport)
#  endif
#else
#  define DC_API __attribute__((visibility("default")))
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* The rule: DC_ABI_VERSION changes whenever a struct layout, an enum value or a function
 * signature or name changes, so a wrapper built for one version never calls into another.
 * Wrappers compare it with dc_abi_version() at load and refuse a mismatch. 2: the header
 * reordering and renames of issue 15. 3: dc_obstacle_set_pose, the safety settings and
 * dc_drone_output's safety fields, dc_trajectory_settings.solver, DC_UP_Y_LEFT for Unity's
 * frame. 4: dc_drone_output.plan_pending and the director's planning settings (issue 14).
 * 5: dc_director_wait_for_plans. 6: dc_view_request.view_tolerance, dc_drone_output's
 * framing_feasible, framing_best_residual and asked_viewpoint, dc_orientation_settings.method
 * and dc_orientation_result.exact (issue 13). 7: dc_director_settings.plan_from_motion
 * (issue 17). 8: dc_director_settings.anticipation_horizon and dc_drone_output.viewpoint_speed
 * (issue 13), DC_SAFETY_FRAMING_HELD (issue 12). */
#define DC_ABI_VERSION 8

/* ------------------------------------------------------------------------------------ */
/* Basic types and ids                                                                  */
/* ------------------------------------------------------------------------------------ */

typedef struct dc_vec3 { double x, y, z; } dc_vec3;
typedef struct dc_vec2 { double x, y; } dc_vec2;

/* Every id type is {int32_t index; uint32_t generation}. index is 1-based: 0 means "none".
 * DC_NULL_ID initialises any id type to none (dc_drone_id d = DC_NULL_ID;) and
 * DC_ID_IS_NULL(id) tests for it; both work from C and C++. A non-null id may still be stale:
 * ask dc_drone_is_valid and friends. */
#define DC_NULL_ID {0, 0}
#define DC_ID_IS_NULL(id) ((id).index == 0)

/* Progress of long work: fraction in [0,1] and a short phase name. Return non-zero to cancel.
 * Called on the calling thread. */
typedef int32_t (*dc_progress_fn)(double fraction, const char* phase, void* user);

/* ------------------------------------------------------------------------------------ */
/* Lifecycle and errors                                                                 */
/* ------------------------------------------------------------------------------------ */

typedef enum dc_status {
  DC_OK = 0,
  DC_ERROR_NULL_ARGUMENT = 1,    /* a required pointer was NULL */
  DC_ERROR_INVALID_ARGUMENT = 2, /* NaN, out of range, negative size, bad enum value */
  DC_ERROR_BAD_SETTINGS = 3,     /* a struct's size field is not its sizeof (not from dc_default_*()) */
  DC_ERROR_UNKNOWN_ID = 4,       /* id never issued, removed, or stale generation */
  DC_ERROR_IO = 5,               /* file missing or unreadable */
  DC_ERROR_BAD_SCENE = 6,        /* mesh empty, NaN vertices, all triangles degenerate ... */
  DC_ERROR_NO_SCENE = 7,         /* the call needs a loaded scene */
  DC_ERROR_CANCELLED = 8,        /* long work stopped by the progress callback */
  DC_ERROR_DEGENERATE = 9,       /* geometric input has no defined answer (coincident targets ...) */
  DC_ERROR_NOT_READY = 10,       /* a prerequisite (roadmap, targets ...) is missing */
  DC_ERROR_BAD_FORMAT = 11,      /* a data file parsed but its content is invalid */
  DC_ERROR_CAPACITY = 12,        /* caller's output array too small; *count says how much is needed */
  DC_ERROR_INTERNAL = 13,        /* a bug in dronecine; the sentence says where */
  DC_STATUS_FORCE32 = 0x7fffffff
} dc_status;

typedef struct dc_context dc_context;

/* DC_ABI_VERSION of the loaded library. */
DC_API int32_t dc_abi_version(void);
/* Library version as "major.minor.patch"; static storage. */
DC_API const char* dc_version_string(void);
/* Creates a context. *out receives it; release with dc_context_destroy. */
DC_API dc_status dc_context_create(dc_context** out);
/* Destroys a context and everything it owns. NULL is accepted and ignored. */
DC_API void dc_context_destroy(dc_context* ctx);
/* The first error recorded since the last call to dc_last_error, as a sentence, then cleared.
 * Returns "" when there is none. Valid until the next call on ctx. */
DC_API const char* dc_last_error(dc_context* ctx);
/* Status of the first error recorded since the last dc_last_error, without clearing it. */
DC_API dc_status dc_last_status(const dc_context* ctx);
/* Short English name of a status ("DC_ERROR_IO"), "DC_STATUS_UNKNOWN" for any other value
 * (status is an int so every value a caller passes is safe); static storage. */
DC_API const char* dc_status_name(int32_t status);

/* ------------------------------------------------------------------------------------ */
/* Scene: static geometry and dynamic obstacles (scene)                                 */
/* ------------------------------------------------------------------------------------ */

typedef enum dc_up_axis {
  DC_UP_Z = 0,      /* the plugin's frame: nothing converted */
  DC_UP_Y = 1,      /* right-handed Y up (glTF 2.0, Godot, BVH): (x, y, z) -> (x, -z, y) */
  DC_UP_Y_LEFT = 2, /* left-handed Y up (Unity: x right, y up, z forward): (x, y, z) -> (x, z, y),
                     * a mirror, so triangle winding is reversed to keep normals outward */
  DC_UP_AXIS_FORCE32 = 0x7fffffff
} dc_up_axis;

typedef struct dc_scene_settings {
  int32_t size;          /* sizeof(dc_scene_settings) */
  int32_t up_axis;       /* dc_up_axis of the asset; default DC_UP_Z */
  double scale;          /* asset units to metres, > 0; default 1 */
  int32_t has_floor;     /* 1: floor_z given below; 0: bottom of the mesh bounds (default) */
  double floor_z;        /* metres, world frame */
  int32_t has_ceiling;   /* 1: ceiling_z given below; 0: top of the mesh bounds (default) */
  double ceiling_z;      /* metres, world frame */
  double bounds_margin;  /* metres added around the mesh bounds in x and y; default 0 */
} dc_scene_settings;

DC_API dc_scene_settings dc_default_scene_settings(void);

/* Loads a scene file (any assimp format: glTF 2.0, OBJ, FBX, ...) replacing the current scene.
 * path: UTF-8. On failure the previous scene stays loaded. */
DC_API dc_status dc_scene_load_file(dc_context* ctx, const char* path, const dc_scene_settings* settings);
/* Loads a scene from a triangle soup: vertex_count xyz triples, triangle_count index triples.
 * The data is copied. */
DC_API dc_status dc_scene_load_arrays(dc_context* ctx, const double* vertices_xyz, int32_t vertex_count,
                                      const int32_t* indices, int32_t triangle_count,
                                      const dc_scene_settings* settings);

typedef struct dc_scene_info {
  int32_t size;               /* sizeof(dc_scene_info), set by the caller */
  int32_t triangle_count;     /* triangles kept */
  int32_t dropped_degenerate; /* zero-area triangles dropped on load */
  int32_t vertex_count;
  dc_vec3 bounds_min;         /* metres, world frame, margin and floor/ceiling applied */
  dc_vec3 bounds_max;
  double floor_z;
  double ceiling_z;
  uint64_t content_hash;      /* hash of the triangles and settings (cache key) */
} dc_scene_info;

DC_API dc_status dc_scene_get_info(dc_context* ctx, dc_scene_info* out);

/* A dynamic obstacle: a sphere, box or capsule moved by the caller. Obstacles belong to the
 * session and survive a scene reload. */
typedef struct dc_obstacle_id { int32_t index; uint32_t generation; } dc_obstacle_id;
static const dc_obstacle_id DC_NULL_OBSTACLE_ID = DC_NULL_ID;

typedef enum dc_shape_kind {
  DC_SHAPE_SPHERE = 0,  /* radius */
  DC_SHAPE_BOX = 1,     /* half_extents, rotated by yaw about Z */
  DC_SHAPE_CAPSULE = 2, /* radius, half_height along Z (segment length 2*half_height) */
  DC_SHAPE_KIND_FORCE32 = 0x7fffffff
} dc_shape_kind;

typedef struct dc_obstacle_desc {
  int32_t size;          /* sizeof(dc_obstacle_desc) */
  int32_t kind;          /* dc_shape_kind; default sphere */
  dc_vec3 centre;        /* metres, world frame */
  double radius;         /* sphere and capsule, > 0; default 0.5 */
  dc_vec3 half_extents;  /* box, each > 0; default 0.5 */
  double half_height;    /* capsule segment half length, >= 0; default 0.5 */
  double yaw;            /* radians about Z */
} dc_obstacle_desc;

DC_API dc_obstacle_desc dc_default_obstacle_desc(void);
DC_API dc_status dc_obstacle_add(dc_context* ctx, const dc_obstacle_desc* desc, dc_obstacle_id* out_id);
/* An obstacle's pose now: centre (m, world frame), yaw (rad about Z) and velocity (m/s, world
 * frame; zero for a still prop). Shape and size stay. The director predicts the obstacle on
 * at this velocity over its safety horizon (dc_safety_settings) and keeps drones clear of it. */
DC_API dc_status dc_obstacle_set_pose(dc_context* ctx, dc_obstacle_id id, dc_vec3 centre, double yaw, dc_vec3 velocity);
DC_API dc_status dc_obstacle_remove(dc_context* ctx, dc_obstacle_id id);
/* 1 if id names a live obstacle of ctx, else 0 (NULL ctx, null, stale or never issued). */
DC_API int32_t dc_obstacle_is_valid(const dc_context* ctx, dc_obstacle_id id);
DC_API dc_status dc_obstacle_count(dc_context* ctx, int32_t* out_count);

typedef enum dc_hit_kind {
  DC_HIT_NONE = 0,     /* nothing within max_distance */
  DC_HIT_MESH = 1,     /* static mesh: triangle is set */
  DC_HIT_OBSTACLE = 2, /* dynamic obstacle: obstacle is set */
  DC_HIT_KIND_FORCE32 = 0x7fffffff
} dc_hit_kind;

typedef struct dc_ray_hit {
  int32_t hit;             /* 1 if something was hit within max_distance */
  int32_t kind;            /* dc_hit_kind */
  double distance;         /* metres along the ray */
  dc_vec3 point;           /* world frame */
  dc_vec3 normal;          /* unit, facing the ray origin */
  int32_t triangle;        /* DC_HIT_MESH: triangle index in the loaded mesh; -1 otherwise */
  dc_obstacle_id obstacle; /* DC_HIT_OBSTACLE: the obstacle hit; DC_NULL_ID otherwise */
} dc_ray_hit;

/* Casts count rays (origin, direction need not be unit) against static geometry and dynamic
 * obstacles (not the bounds). */
DC_API dc_status dc_scene_raycast(dc_context* ctx, const dc_vec3* origins, const dc_vec3* directions,
                                  int32_t count, double max_distance, dc_ray_hit* out_hits);
/* *out_visible = 1 if the segment a-b is free of static geometry and dynamic obstacles. */
DC_API dc_status dc_scene_segment_visible(dc_context* ctx, dc_vec3 a, dc_vec3 b, int32_t* out_visible);
/* Distance from p to the nearest static triangle or obstacle (FCL); 0 inside a closed mesh
 * or an obstacle. *out_closest receives the nearest surface point (may be NULL). */
DC_API dc_status dc_scene_clearance(dc_context* ctx, dc_vec3 p, double* out_distance, dc_vec3* out_closest);
/* *out_collides = 1 if a sphere (centre, radius >= 0) intersects static geometry, an obstacle
 * or lies outside the scene bounds. */
DC_API dc_status dc_scene_sphere_collides(dc_context* ctx, dc_vec3 centre, double radius, int32_t* out_collides);

/* Free volume of the scene bounds (m^3) outside static geometry and obstacles, estimated
 * from `samples` deterministic random points (1..10^7). */
DC_API dc_status dc_scene_free_volume(dc_context* ctx, int32_t samples, double* out_m3);

/* ------------------------------------------------------------------------------------ */
/* Roadmap of free space (roadmap)                                                      */
/* ------------------------------------------------------------------------------------ */

/* Roadmap: overlapping spheres of static free space (radius = clearance - drone_radius), nodes
 * are portals (the disks where two spheres meet), edges join portals sharing a sphere.
 * The director plans on it; without one, requests fly straight lines when those are free.
 * Inspection and the planners themselves are in the toolkit part. See docs/roadmap.md. */


typedef struct dc_roadmap_settings {
  int32_t size;               /* sizeof(dc_roadmap_settings) */
  uint64_t seed;              /* sampling seed; same seed, same roadmap; default 1 */
  double drone_radius;        /* metres, > 0; default 0.35 (AR.Drone hull + tracking error) */
  double min_sphere_radius;   /* metres, > 0; default 0.25 */
  double max_sphere_radius;   /* metres, >= min; default 2.0 (splits halls into several spheres) */
  int32_t coverage_samples;   /* consecutive covered random samples that end sampling; default 300 */
  int32_t max_spheres;        /* 1..40000; default 8000 */
  int32_t frontier_samples;   /* points probed around each new sphere, 0..1000; default 20 */
  double min_portal_radius;   /* metres, >= 0; thinner portals are dropped; default 0.1 */
  int32_t visibility_rays;    /* rays per sphere pair, 1..255; default 8 */
  double visibility_range;    /* metres between sphere surfaces beyond which pairs count as occluded; 0 = all (default) */
  int32_t threads;            /* worker threads, 1..64; results do not depend on it; default 2 */
} dc_roadmap_settings;

DC_API dc_roadmap_settings dc_default_roadmap_settings(void);

/* Builds the roadmap of the loaded scene, or loads it from cache_path (UTF-8, may be NULL for
 * no cache) when that file was written for the same scene hash and settings. A stale or
 * corrupt cache is rebuilt and overwritten (dc_roadmap_cache_message says why). progress may
 * be NULL; returning non-zero from it stops the build with DC_ERROR_CANCELLED, and the
 * previous roadmap (if any) stays. It runs on the calling thread. Off the engine thread: a
 * second context (same scene) builds on a worker thread into cache_path while the engine's
 * context keeps calling dc_step on its previous roadmap; then this call on the engine's
 * context with the same settings and cache_path is a load (docs/director.md). */
DC_API dc_status dc_roadmap_build(dc_context* ctx, const dc_roadmap_settings* settings, const char* cache_path,
                                  dc_progress_fn progress, void* user);

typedef enum dc_cache_outcome {
  DC_CACHE_NOT_USED = 0,       /* no cache path given */
  DC_CACHE_LOADED = 1,         /* loaded from the cache */
  DC_CACHE_BUILT_SAVED = 2,    /* no cache file: built and saved */
  DC_CACHE_REBUILT = 3,        /* cache stale or corrupt: rebuilt and replaced */
  DC_CACHE_OUTCOME_FORCE32 = 0x7fffffff
} dc_cache_outcome;

typedef struct dc_roadmap_stats {
  int32_t size;                /* sizeof(dc_roadmap_stats), set by the caller */
  int32_t sphere_count;
  int32_t node_count;          /* portals */
  int32_t edge_count;          /* undirected */
  double mean_sphere_radius;   /* metres */
  double mean_visibility;      /* mean sphere-pair visibility in [0,1], over up to 64 evenly spaced rows */
  double build_seconds;        /* wall time of the last build or load */
  int32_t cache_outcome;       /* dc_cache_outcome of the last build */
  int32_t blocked_nodes;       /* nodes touched by obstacles or regions at the last update */
  int32_t blocked_spheres;
  int32_t unreachable_nodes;   /* tagged by the last plan's drone motion */
  uint64_t scene_hash;         /* content hash of the scene it was built for */
} dc_roadmap_stats;

DC_API dc_status dc_roadmap_get_stats(dc_context* ctx, dc_roadmap_stats* out);
/* One sentence on what the last build did with its cache. Valid until the next call on ctx. */
DC_API dc_status dc_roadmap_cache_message(dc_context* ctx, const char** out_message);

/* Half-space normal . x <= offset (normal need not be unit); a region is the intersection
 * of its planes. */
typedef struct dc_plane { dc_vec3 normal; double offset; } dc_plane;
/* Replaces the caller's convex no-fly regions (e.g. another drone's frustum): planes holds
 * region_count groups of plane_counts[i] planes each. region_count 0 clears them. */
DC_API dc_status dc_roadmap_set_regions(dc_context* ctx, const dc_plane* planes, const int32_t* plane_counts,
                                        int32_t region_count);
/* Re-tags nodes against the current obstacles and regions (plans and checks do this too). */
DC_API dc_status dc_roadmap_update(dc_context* ctx);

/* ------------------------------------------------------------------------------------ */
/* Targets and drones (director)                                                        */
/* ------------------------------------------------------------------------------------ */

/* The director (paper section 3) keeps drones and targets, turns requests into paths,
 * C4 trajectories and commands. An engine calls, each frame: dc_target_set_pose for each
 * actor, dc_step (with the tracked drone states), then dc_step_results (the commands). */

typedef struct dc_target_id { int32_t index; uint32_t generation; } dc_target_id;
static const dc_target_id DC_NULL_TARGET_ID = DC_NULL_ID;

/* position: the framed point (head), m, world frame; yaw: facing, rad (0 faces +Y). */
DC_API dc_status dc_target_add(dc_context* ctx, dc_vec3 position, double yaw, dc_target_id* out_id);
DC_API dc_status dc_target_remove(dc_context* ctx, dc_target_id id);
/* The actor's pose this frame. velocity: m/s, world frame, used to anticipate the actor's
 * motion. Zero: the director estimates it from successive poses (filtered), so pass the real
 * value when known. */
DC_API dc_status dc_target_set_pose(dc_context* ctx, dc_target_id id, dc_vec3 position, double yaw, dc_vec3 velocity);
/* 1 if id names a live target of ctx, else 0 (NULL ctx, null, stale or never issued). */
DC_API int32_t dc_target_is_valid(const dc_context* ctx, dc_target_id id);

typedef struct dc_drone_id { int32_t index; uint32_t generation; } dc_drone_id;
static const dc_drone_id DC_NULL_DRONE_ID = DC_NULL_ID;

typedef enum dc_role { DC_ROLE_MASTER = 0, DC_ROLE_SLAVE = 1, DC_ROLE_FORCE32 = 0x7fffffff } dc_role;
typedef enum dc_mode {
  DC_MODE_IDLE = 0,    /* hovering where it was told to hold */
  DC_MODE_FRAMING = 1, /* flying to and keeping a framing of one or two targets */
  DC_MODE_SKETCH = 2,  /* following a sketched path at the user's speed */
  DC_MODE_FORCE32 = 0x7fffffff
} dc_mode;

/* The autopilot model of a drone and its LQR tracking weights (paper 6.4); used by the
 * director for every drone (dc_drone_settings.control) and by dc_controller_step. */
typedef struct dc_controller_settings {
  int32_t size;                   /* sizeof(dc_controller_settings) */
  double period;                  /* s between commands, (0, 1]; default 1/30 */
  double max_tilt;                /* rad, roll/pitch at command 1; default 12 deg */
  double max_vertical_speed;      /* m/s at command 1; default 1 */
  double max_yaw_rate;            /* rad/s at command 1; default 100 deg/s */
  double attitude_time_constant;  /* s, first-order tilt response; default 0.15 */
  double vertical_time_constant;  /* s; default 0.3 */
  double yaw_time_constant;       /* s; default 0.2 */
  double drag;                    /* 1/s, linear drag; default 0.5 */
  int32_t has_gimbal;             /* 1 (default): gimbal_tilt is commanded; 0: always 0 */
  double gimbal_min;              /* rad, camera tilt interval; default -80 deg */
  double gimbal_max;              /* rad; default 20 deg */
  double weight_position;         /* LQR state weights (per m, m/s, rad squared) ... */
  double weight_velocity;
  double weight_tilt;
  double weight_tilt_command;     /* ... and command weights (per unit command squared) */
  double weight_altitude;
  double weight_vertical_velocity;
  double weight_vertical_command;
  double weight_yaw;
  double weight_yaw_rate;
  double weight_yaw_command;
} dc_controller_settings;

DC_API dc_controller_settings dc_default_controller_settings(void);

/* A drone's measured state. roll > 0: right side down; pitch > 0: nose up (radians); yaw and
 * yaw_rate in dronecine's convention (0 looks along +Y, > 0 turns counter-clockwise). */
typedef struct dc_drone_state {
  dc_vec3 position;  /* m, world frame */
  dc_vec3 velocity;  /* m/s, world frame */
  double roll, pitch, yaw, yaw_rate;
} dc_drone_state;


typedef struct dc_drone_settings {
  int32_t size;            /* sizeof(dc_drone_settings) */
  double fov_h;            /* rad, horizontal camera FOV; default 78 deg (AR.Drone 2.0: 92 deg diagonal) */
  double aspect;           /* width / height; default 16/9 */
  double tilt_min;         /* rad, gimbal interval; default 0 (fixed camera) */
  double tilt_max;         /* rad; default 0 */
  double safety_distance;  /* m, never closer to a target; default 1 */
  double radius;           /* m, hull plus tracking error, (0, 10]; default 0.35 */
  double max_speed;        /* m/s along trajectories; default 2 */
  double max_acceleration; /* m/s^2; default 1.5 */
  int32_t role;            /* dc_role; default master (only the first master added stays master) */
  dc_controller_settings control; /* autopilot model and LQR weights; gimbal taken from tilt_min/max */
} dc_drone_settings;

DC_API dc_drone_settings dc_default_drone_settings(void);
DC_API dc_status dc_drone_add(dc_context* ctx, const dc_drone_settings* settings, const dc_drone_state* initial,
                              dc_drone_id* out_id);
DC_API dc_status dc_drone_remove(dc_context* ctx, dc_drone_id id);
/* 1 if id names a live drone of ctx, else 0 (NULL ctx, null, stale or never issued). */
DC_API int32_t dc_drone_is_valid(const dc_context* ctx, dc_drone_id id);

/* ------------------------------------------------------------------------------------ */
/* Requests: what each drone should film (director)                                     */
/* ------------------------------------------------------------------------------------ */

/* A framing: targets, their desired screen positions ([-1,1]^2, +y up) and the view angle
 * (phi, theta of the Drone Toric Space, each in [-1,1]); one target also takes a distance. */
typedef struct dc_view_request {
  int32_t size;            /* sizeof(dc_view_request) */
  int32_t target_count;    /* 1 or 2; default 2 */
  dc_target_id targets[2];
  dc_vec2 screen[2];       /* default (-1/3, 0) and (1/3, 0): the thirds */
  double distance;         /* m, one target only (>= safety distance); default 3 */
  double phi;              /* default 0.1: slightly above */
  double theta;            /* default 0.5: apex view */
  double occlusion_weight; /* w_o in [0,1] of the tau-space planner; default 0.5 */
  /* How far (in DTS units: phi and theta each span [-1,1]) the viewpoint may move from
   * (phi, theta) so that the zero-roll camera places both targets exactly (docs/toric.md,
   * roll-aware viewpoints). 0 (the default) keeps the asked view angle, the paper's viewpoint;
   * 0.3 lets it move a 15% step of theta's range (opt-in: docs/benchmarks.md, held framing). */
  double view_tolerance;
} dc_view_request;

DC_API dc_view_request dc_default_view_request(void);
DC_API dc_status dc_drone_request_framing(dc_context* ctx, dc_drone_id drone, const dc_view_request* view);
/* points: the user's 3D sketch (m, world frame, heights included), count >= 2, copied.
 * framed: targets to keep framed along the way, or NULL (camera looks ahead). */
DC_API dc_status dc_drone_request_sketch(dc_context* ctx, dc_drone_id drone, const dc_vec3* points, int32_t count,
                                         const dc_view_request* framed);
DC_API dc_status dc_drone_request_hold(dc_context* ctx, dc_drone_id drone);
/* m/s along a sketched path, clamped to [0, max_speed]. */
DC_API dc_status dc_drone_set_speed_input(dc_context* ctx, dc_drone_id drone, double speed);
/* Makes a drone the master; the previous master becomes a slave (section 7). It takes effect
 * at once: a slave inside the new master's shot with no framing free of it stands by just
 * outside the shot, across its nearest side (docs/coordination.md). */
DC_API dc_status dc_drone_make_master(dc_context* ctx, dc_drone_id drone);

/* ------------------------------------------------------------------------------------ */
/* The frame: dc_step (director)                                                        */
/* ------------------------------------------------------------------------------------ */

/* What a drone keeps clear of, as indexed in dc_drone_output.clearance. */
typedef enum dc_hazard_kind {
  DC_HAZARD_STATIC = 0,   /* the scene's static mesh */
  DC_HAZARD_OBSTACLE = 1, /* dynamic obstacles, predicted at their velocity */
  DC_HAZARD_DRONE = 2,    /* other drones (their centre to this drone's centre, minus their radius) */
  DC_HAZARD_BOUNDS = 3,   /* the flight bounds, floor and ceiling */
  DC_HAZARD_REGION = 4,   /* the caller's no-fly regions (dc_roadmap_set_regions) */
  DC_HAZARD_TARGET = 5,   /* actors: a vertical capsule from the framed point down to the floor */
  DC_HAZARD_KIND_FORCE32 = 0x7fffffff
} dc_hazard_kind;
#define DC_HAZARD_KIND_COUNT 6

typedef enum dc_safety_flag {
  DC_SAFETY_FILTERED = 1, /* the last-line filter changed the controller's command */
  DC_SAFETY_DODGING = 2,  /* a moving hazard is predicted at the goal: flying to a dodge point */
  DC_SAFETY_ESCAPING = 4, /* inside radius + margin of something: leaving along rising clearance */
  DC_SAFETY_FRAMING_HELD = 8, /* a warning, not an error: the two framed targets coincide (< 1 cm),
                               * which no camera position can frame apart; the drone keeps its last
                               * viewpoint (safety layer on as always) until they separate */
  DC_SAFETY_FLAG_FORCE32 = 0x7fffffff
} dc_safety_flag;

/* How every drone of the context is kept clear of everything it knows about: static
 * geometry, obstacles (predicted at their velocity), other drones, the bounds, the caller's
 * no-fly regions and actors. Safety wins over framing. */
typedef struct dc_safety_settings {
  int32_t size;          /* sizeof(dc_safety_settings) */
  double margin;         /* m kept beyond each drone's radius, [0, 5]; default 0.2 */
  double horizon;        /* s of constant-velocity prediction, [0.5, 30]; default 2.5 */
  double brake_fraction; /* of g tan(max_tilt) the filter counts on to brake, (0, 1]; default 0.7 */
  double target_radius;  /* m, an actor's body radius, [0, 2]; default 0.3 */
  int32_t filter;        /* 1: the last-line filter shapes every command (default); 0: off (diagnostics) */
} dc_safety_settings;

DC_API dc_safety_settings dc_default_safety_settings(void);
DC_API dc_status dc_safety_set(dc_context* ctx, const dc_safety_settings* settings);
DC_API dc_status dc_safety_get(dc_context* ctx, dc_safety_settings* out);

typedef struct dc_tracked_drone {
  dc_drone_id id;
  dc_drone_state state;
  double gimbal_tilt; /* rad, as measured */
} dc_tracked_drone;

/* How the director plans. Asynchronous (what dc_context_create gives, for engines): requests
 * and replans are planned and smoothed on the library's worker threads from a snapshot of the
 * director's roadmap overlay and the obstacles taken when the plan is asked for; dc_step never
 * waits for them, and a drone takes up its new curve in the first dc_step after it is ready
 * (dc_drone_output.plan_pending says which drones wait). Meanwhile the drone keeps following
 * its current curve or holds station, and the safety layer (dodge, escape, filter) runs on it
 * in every dc_step. Synchronous (what the host and the tests use unless told otherwise):
 * dc_step plans inline, so the same inputs give the same trajectories on every machine
 * (deterministic replay, the host's trajectory hash). The numbers are the
 * director's tuning, each with its unit and why it was chosen in docs/director.md. */
typedef struct dc_director_settings {
  int32_t size;                   /* sizeof(dc_director_settings) */
  int32_t synchronous;            /* 1: plan inside dc_step; default 0 */
  int32_t planner_threads;        /* worker threads, 1..16; default 1 */
  double replan_distance;         /* m: the framing goal moved this far, plan again; default 0.75 */
  double min_replan_interval;     /* s between replans of one drone; default 0.5 */
  double framing_speed_fraction;  /* (0,1] of max_speed cruised in framing mode; default 0.6 */
  double end_capture;             /* m from the path's end: track the live viewpoint; default 0.3 */
  double exclusion_time;          /* s a slave framing whose plan failed is not assigned; default 3 */
  double drone_clearance;         /* m between drones beyond their radii; default 0.5 */
  double fallback_grace;          /* s a fallback path is not re-checked; default 2 */
  double coordination_tolerance;  /* m and rad of change before coordinating again; default 0.1 */
  double fallback_region_margin;  /* m beyond two radii: regions a fallback plan drops; default 0.5 */
  double lead_in_min_distance;    /* m: a sketch starting nearer needs no lead-in; default 0.05 */
  double max_screen_x;            /* |x| limit of slaves' two-target framings; default 0.9 */
  double single_target_screen_y;  /* screen y of slaves' one-target framings; default 0.15 */
  double standby_screen_x;        /* +-x of the targets for a slave standing by; default 0.3 */
  double frustum_far_clip;        /* m: reach of the master's shot as a region; default 40 */
  double drone_prediction;        /* s: other drones' planning boxes reach this far ahead; default 1 */
  int32_t plan_from_motion;       /* 1: replans start with the drone's velocity and acceleration; default 0 */
  /* s, [0, 10]: framing goals are planned for the targets predicted from their velocities
   * (dc_target_set's, else estimated from their poses) over the time the drone needs to meet
   * its moving viewpoint (0 when it cannot catch it even at max_speed; shortened where the
   * predicted viewpoint leaves free space), at most this far ahead, and the drone follows
   * the moving viewpoint with its velocity as feed-forward; 0 plans for where the targets
   * are now. docs/director.md. */
  double anticipation_horizon;
} dc_director_settings;

DC_API dc_director_settings dc_default_director_settings(void);
/* Validates and applies. Changing planner_threads or going synchronous waits for plans
 * already running on the workers (not for queued ones) and asks them again. */
DC_API dc_status dc_director_set_settings(dc_context* ctx, const dc_director_settings* settings);
DC_API dc_status dc_director_get_settings(dc_context* ctx, dc_director_settings* out);

typedef struct dc_planning_stats {
  int32_t size;        /* sizeof(dc_planning_stats), set by the caller */
  int32_t pending;     /* drones waiting for a plan after the last dc_step */
  int64_t requested;   /* plans asked for since the context was created */
  int64_t adopted;     /* plans a drone took up (found or not) */
  int64_t superseded;  /* dropped for a newer request of the same drone */
  int64_t discarded;   /* dropped because the drone was removed or told to hold meanwhile */
} dc_planning_stats;

/* requested = adopted + superseded + discarded + plans still running or queued. */
DC_API dc_status dc_director_get_planning_stats(dc_context* ctx, dc_planning_stats* out);

/* Blocks until this context's workers hold no queued or running plan (nor slave coordination),
 * at most timeout_seconds (> 0, finite); what finished is taken up by the next dc_step. For
 * tests and for repeatable runs of the asynchronous mode (calling it before every dc_step
 * makes every plan land in the step after the one that asked for it, whatever the machine's
 * speed); an engine's frame loop never calls it. DC_ERROR_NOT_READY if work is still running
 * at the timeout; DC_OK at once in synchronous mode or before the first request. */
DC_API dc_status dc_director_wait_for_plans(dc_context* ctx, double timeout_seconds);

/* Advances the director by dt seconds (0 < dt <= 1) with the tracked drones (drones not
 * listed keep their last state). Replans when a path would collide or the targets moved;
 * moves a drone out of a moving hazard's predicted way; every command it returns has passed
 * the safety filter (dc_safety_settings). Never changes the caller's roadmap regions.
 * Never waits for planning unless dc_director_settings.synchronous is set: the safety layer
 * runs in every step, also for a drone whose plan is pending. An asynchronous plan that
 * failed with an error is reported by the dc_step that receives it: that step's outputs are
 * complete and its status and dc_last_error name the plan's error. */
DC_API dc_status dc_step(dc_context* ctx, double dt, const dc_tracked_drone* tracked, int32_t count);

/* ------------------------------------------------------------------------------------ */
/* Results of the last step (director)                                                  */
/* ------------------------------------------------------------------------------------ */

/* AR.Drone 2.0 inputs, each in [-1, 1], with AT*PCMD's signs so a link forwards them as is:
 * roll > 0 tilts right, pitch > 0 nose up (moves backwards), vertical_speed > 0 climbs,
 * yaw_rate > 0 turns clockwise seen from above. gimbal_tilt: rad within the gimbal interval. */
typedef struct dc_command {
  double roll, pitch, vertical_speed, yaw_rate;
  double gimbal_tilt;
} dc_command;

typedef enum dc_plan_status {
  DC_PLAN_EXACT = 0,         /* path found between the requested endpoints */
  DC_PLAN_APPROXIMATE = 1,   /* best effort: an endpoint was snapped to the roadmap */
  DC_PLAN_NO_PATH = 2,
  DC_PLAN_INVALID_START = 3, /* start inside an obstacle or outside the bounds */
  DC_PLAN_INVALID_GOAL = 4,
  DC_PLAN_TIMEOUT = 5,       /* max_expansions reached */
  DC_PLAN_STATUS_FORCE32 = 0x7fffffff
} dc_plan_status;

typedef enum dc_smooth_status {
  DC_SMOOTH_OPTIMAL = 0,        /* the solver converged */
  DC_SMOOTH_APPROXIMATE = 1,    /* iteration limit / acceptable stop: best feasible iterate */
  DC_SMOOTH_SOLVER_FAILED = 2,  /* the solver failed: the curve through the given key points */
  DC_SMOOTH_NOT_OPTIMISED = 3,  /* no free key point, or optimise = 0 */
  DC_SMOOTH_STATUS_FORCE32 = 0x7fffffff
} dc_smooth_status;

typedef struct dc_drone_output {
  dc_drone_id id;
  int32_t mode;            /* dc_mode */
  int32_t role;            /* dc_role */
  int32_t plan_status;     /* dc_plan_status of the last plan */
  int32_t smooth_status;   /* dc_smooth_status of the last smoothing */
  int32_t replanned;       /* 1 if a new path was planned in this step */
  int32_t replans;         /* plans since the request */
  dc_command command;      /* send this to the drone */
  dc_vec3 goal;            /* m, the reference point tracked now */
  dc_vec3 goal_velocity;   /* m/s */
  double goal_yaw;         /* rad */
  double goal_tilt;        /* rad */
  dc_vec3 viewpoint;       /* m, where the request puts the drone (end of the path) */
  double progress;         /* fraction of the path's arc length done */
  double orientation_residual; /* mean screen error of the framed targets (normalised units) */
  double planning_ms;      /* of the plan taken up in this step (asynchronous: spent on a worker) */
  double smoothing_ms;
  int32_t framing;         /* slaves: index of the library framing assigned, -1 none */
  int32_t hard_conflicts;  /* conflicts of the current assignment involving this drone */
  int32_t soft_conflicts;
  int32_t framed_count;    /* targets the camera frames now (0: none) */
  dc_target_id framed[2];  /* ... which ones */
  dc_vec2 framed_screen[2];/* ... and where on screen they are wanted */
  /* Safety (docs/safety.md). Per dc_hazard_kind, m from the drone's centre (tracked state) to
   * the nearest surface of that kind; a value below the drone's radius means contact; +inf
   * when there is none of that kind. */
  double clearance[DC_HAZARD_KIND_COUNT];
  int32_t safety_flags;    /* dc_safety_flag bits of this step */
  int32_t threat_kind;     /* dc_hazard_kind of the hazard predicted at the goal or drone, -1 none */
  double threat_time;      /* s until it is predicted within radius + margin + 0.25 m */
  int32_t plan_pending;    /* 1 while a plan for this drone runs on a worker: meanwhile it keeps
                            * flying its current curve, or holds station if it has none,
                            * with the safety layer on as always */
  /* Framing mode: 1 if the request can be realised (mean screen error <= 0.02 normalised
   * units) from a viewpoint within its view_tolerance, 0 if not; set when the request is made
   * (dc_drone_request_framing) and updated as the targets move. -1 in other modes. */
  int32_t framing_feasible;
  double framing_best_residual; /* the best mean screen error found for the request (normalised units) */
  dc_vec3 asked_viewpoint;      /* m: the DTS point of the asked (phi, theta); viewpoint differs by the roll-aware move */
  /* m/s: how fast the targets' motion moves the framing's viewpoint now (0 in other modes).
   * Above the drone's max_speed the drone cannot keep the shot: it lags its viewpoint. */
  double viewpoint_speed;
} dc_drone_output;

/* The outputs of the last dc_step, one per drone. *out is valid until the next dc_step,
 * dc_drone_add or dc_drone_remove. */
DC_API dc_status dc_step_results(dc_context* ctx, const dc_drone_output** out, int32_t* out_count);
/* The drone's planned polyline (portal centres), valid until the next mutating call. */
DC_API dc_status dc_drone_get_path(dc_context* ctx, dc_drone_id drone, const dc_vec3** out_points, int32_t* out_count);
/* count >= 2 positions along the drone's current smoothed trajectory, uniform in time;
 * *out_written = 0 when it has none. */
DC_API dc_status dc_drone_sample_trajectory(dc_context* ctx, dc_drone_id drone, int32_t count, dc_vec3* out_positions,
                                            int32_t* out_written);

/* ------------------------------------------------------------------------------------ */
/* Framing library and multi-drone coordination (coordinate)                            */
/* ------------------------------------------------------------------------------------ */

/* With a framing library loaded and at least one slave, every dc_step assigns the slaves a
 * framing around the master's targets (min-conflict first, local repair after), flies them
 * there and plans them around the master's frustum. dc_drone_make_master switches. */

/* Loads and validates a framing library (JSON, see samples/framings.json); replaces the
 * previous one only if the file is valid. */
DC_API dc_status dc_framing_library_load(dc_context* ctx, const char* path);
DC_API dc_status dc_framing_library_count(dc_context* ctx, int32_t* out_count);

typedef struct dc_framing_info {
  int32_t size;          /* sizeof(dc_framing_info), set by the caller */
  char name[64];         /* UTF-8, NUL-terminated (truncated) */
  int32_t target_count;  /* 1 or 2 */
  int32_t subject;       /* one-target framings: 0 = A, 1 = B */
  double alpha_min, alpha_max; /* rad (two targets) or m (one target: distance) */
  double phi_min, phi_max;
  double theta_min, theta_max;
} dc_framing_info;

DC_API dc_status dc_framing_library_get(dc_context* ctx, int32_t index, dc_framing_info* out);

typedef struct dc_coordination_stats {
  int32_t size;             /* sizeof(dc_coordination_stats), set by the caller */
  int32_t active;           /* 1 if the last step coordinated slaves */
  int32_t assignments;      /* full min-conflict runs so far */
  int32_t repairs;          /* local repairs that reassigned someone */
  int32_t last_reassigned;  /* drones reassigned in the last step */
  int32_t hard_conflicts;   /* in the current assignment */
  int32_t soft_conflicts;
  double last_ms;           /* coordination time in the last step */
} dc_coordination_stats;

DC_API dc_status dc_coordination_get_stats(dc_context* ctx, dc_coordination_stats* out);

/* ==================================================================================== */
/*                                                                                      */
/*   TOOLKIT: the building blocks behind dc_step, one piece at a time.                  */
/*   Nothing above needs anything below.                                               */
/*                                                                                      */
/* ==================================================================================== */

/* ------------------------------------------------------------------------------------ */
/* Camera model (geometry)                                                              */
/* ------------------------------------------------------------------------------------ */

/* Camera model: horizontal FOV, aspect, normalised screen coordinates in [-1,1]^2 (+x right,
 * +y up). Camera rotation R = Rz(yaw) * Rx(pitch + tilt) * Ry(roll), columns (right,
 * forward, up); yaw 0 looks +Y, positive yaw turns left, positive tilt looks up. */
typedef struct dc_camera {
  int32_t size;     /* sizeof(dc_camera) */
  double fov_h;     /* horizontal field of view, radians, in (0, pi); default pi/2 */
  double aspect;    /* width / height, > 0; default 16/9 */
  double near_clip; /* metres, > 0; default 0.05 */
  double far_clip;  /* metres, > near_clip; default 1000 */
} dc_camera;

DC_API dc_camera dc_default_camera(void);

/* A drone configuration q = (x, y, z, roll, pitch, yaw, tilt); the camera sits at position. */
typedef struct dc_drone_pose {
  dc_vec3 position;                /* metres, world frame */
  double roll, pitch, yaw, tilt;   /* radians */
} dc_drone_pose;

/* Projects count world points: out_screen[i] normalised screen coordinates (finite, meaningful
 * only when out_in_front[i] = 1). out_in_front may be NULL. */
DC_API dc_status dc_camera_project(dc_context* ctx, const dc_camera* camera, const dc_drone_pose* pose,
                                   const dc_vec3* points, int32_t count, dc_vec2* out_screen, int32_t* out_in_front);
/* out_inside[i] = 1 if points[i] lies in the view frustum (near..far, inside [-1,1]^2). */
DC_API dc_status dc_camera_frustum_contains(dc_context* ctx, const dc_camera* camera, const dc_drone_pose* pose,
                                            const dc_vec3* points, int32_t count, int32_t* out_inside);


/* ------------------------------------------------------------------------------------ */
/* Drone Toric Space (toric)                                                            */
/* ------------------------------------------------------------------------------------ */

/* Drone Toric Space coordinate (paper section 4, docs/toric.md). Two targets: alpha is the
 * angle (radians) under which the camera sees A and B; one target: alpha is the sphere radius
 * (metres). phi in [-1,1]: 0 at the targets' height, +1 above, -1 below. theta in [-1,1]:
 * two targets: 0 behind B, +-1 behind A, > 0 on the (B - A) x Z side of the line of interest;
 * one target: 0 in front of it, +-1 behind, > 0 towards its left. */
typedef struct dc_dts_coord { double alpha, phi, theta; } dc_dts_coord;

typedef enum dc_safety_type {
  DC_SAFETY_NONE = 0,
  DC_SAFETY_CONCAVE = 1, /* type #1: sphere, concave */
  DC_SAFETY_CONVEX = 2,  /* type #2: sphere, convex */
  DC_SAFETY_PLANE = 3,   /* type #3: plane orthogonal to AB */
  DC_SAFETY_TYPE_FORCE32 = 0x7fffffff
} dc_safety_type;

typedef enum dc_camera_region {
  DC_REGION_EXTERNAL_A = 0,      /* |theta| in (0.875, 1] */
  DC_REGION_EXTERNAL_APEX_A = 1, /* |theta| in (0.625, 0.875] */
  DC_REGION_APEX = 2,            /* |theta| in [0.375, 0.625] */
  DC_REGION_EXTERNAL_APEX_B = 3, /* |theta| in [0.125, 0.375) */
  DC_REGION_EXTERNAL_B = 4,      /* |theta| in [0, 0.125) */
  DC_CAMERA_REGION_FORCE32 = 0x7fffffff
} dc_camera_region;

/* World position of a two-target DTS coordinate; a, b: targets (metres, world frame), d_s:
 * safety distance (metres, > 0). alpha must be in (0, max_alpha] (dc_dts_get_surface_info). */
DC_API dc_status dc_dts_to_world(dc_context* ctx, dc_vec3 a, dc_vec3 b, double d_s, dc_dts_coord c, dc_vec3* out);
/* DTS coordinate of a world position. Positions on no surface (closer than d_s to a target,
 * inside the max_alpha sphere, on the axis beyond the safety points) get the coordinate of the
 * nearest surface along the ray from the targets' midpoint; *out_on_surface (may be NULL) says
 * whether p itself round-trips. */
DC_API dc_status dc_dts_from_world(dc_context* ctx, dc_vec3 a, dc_vec3 b, double d_s, dc_vec3 p, dc_dts_coord* out,
                                   int32_t* out_on_surface);
/* "single": the one-target space of section 4, a sphere of radius alpha >= d_s around a
 * target facing yaw (radians, 0 faces +Y), instead of the two-target toric surfaces. */
DC_API dc_status dc_dts_single_to_world(dc_context* ctx, dc_vec3 target, double yaw, double d_s, dc_dts_coord c, dc_vec3* out);
/* One-target coordinate of p: alpha is the distance, raised to d_s inside the safety sphere. */
DC_API dc_status dc_dts_single_from_world(dc_context* ctx, dc_vec3 target, double yaw, double d_s, dc_vec3 p, dc_dts_coord* out);
/* Angle (radians) between the view rays through two screen positions. */
DC_API dc_status dc_dts_alpha_from_screen(dc_context* ctx, dc_vec2 screen_a, dc_vec2 screen_b, const dc_camera* camera,
                                          double* out_alpha);
/* Camera region of theta (dc_camera_region) and the [lo, hi] interval of |theta| it covers. */
DC_API dc_status dc_dts_region(dc_context* ctx, double theta, int32_t* out_region, double* out_lo, double* out_hi);

typedef struct dc_dts_surface_info {
  double max_alpha;      /* radians: largest alpha with a surface for these targets and d_s */
  double plane_alpha;    /* radians: alpha whose safety replacements are planes (type #3) */
  int32_t safety_type;   /* dc_safety_type near A and near B (the same by symmetry) */
  double junction_theta; /* |theta| in [1 - j, j] is the pure toric part */
  double toric_radius;   /* metres: radius r of the toric arc */
  double safety_curvature; /* 1/metres: signed curvature of the replacement arcs */
} dc_dts_surface_info;

/* Properties of the surface of angle alpha (radians) for targets a, b and safety d_s. */
DC_API dc_status dc_dts_get_surface_info(dc_context* ctx, dc_vec3 a, dc_vec3 b, double d_s, double alpha,
                                         dc_dts_surface_info* out);

/* ------------------------------------------------------------------------------------ */
/* Feasible orientation (orientation)                                                   */
/* ------------------------------------------------------------------------------------ */

/* Feasible orientation (paper section 4.1): roll = pitch = 0, yaw free, tilt clamped to
 * [tilt_min, tilt_max] (a fixed camera is [0, 0]). docs/toric.md derives the exact solver. */
typedef enum dc_orientation_method {
  DC_ORIENT_EXACT = 0,      /* closed form when an exact pose exists, else least mean error (multistart) */
  DC_ORIENT_ALGORITHM1 = 1, /* the paper's alternating yaw/tilt corrections (can stop at a wrong fixed point) */
  DC_ORIENT_METHOD_FORCE32 = 0x7fffffff
} dc_orientation_method;

typedef struct dc_orientation_settings {
  int32_t size;           /* sizeof(dc_orientation_settings) */
  int32_t method;         /* dc_orientation_method; default DC_ORIENT_EXACT */
  double tilt_min;        /* radians, >= -pi/2; default -pi/2 */
  double tilt_max;        /* radians, <= pi/2, >= tilt_min; default pi/2 */
  double epsilon;         /* radians: stop when both corrections (exact: the search step) are below; default 1e-12 */
  int32_t max_iterations; /* iteration cap (exact: per local search), >= 1; default 500 */
} dc_orientation_settings;

DC_API dc_orientation_settings dc_default_orientation_settings(void);

typedef struct dc_target_residual {
  dc_vec2 screen;      /* where the target projects (normalised screen coordinates) */
  int32_t in_front;    /* 1 if in front of the camera */
  double screen_error; /* distance to the desired position; 4 + angle_error if behind */
  double angle_error;  /* radians between the desired view ray and the target direction */
} dc_target_residual;

typedef struct dc_orientation_result {
  double roll, pitch, yaw, tilt;    /* radians; roll and pitch are always 0 */
  double mean_screen_error;         /* mean of the residuals' screen_error */
  double initial_mean_screen_error; /* the same for the look-at initialisation (never smaller) */
  int32_t iterations;               /* algorithm 1: alternations; exact: error evaluations */
  int32_t converged;                /* 1 if the returned pose is where the method stopped by its own criterion */
  int32_t exact;                    /* 1 if every target is within 1e-9 of its desired position */
} dc_orientation_result;

/* Orientation of a drone hovering at position (metres, world frame) that puts count >= 1
 * targets at desired_screen. out_residuals: count entries, may be NULL. */
DC_API dc_status dc_orientation_solve(dc_context* ctx, dc_vec3 position, const dc_vec3* targets,
                                      const dc_vec2* desired_screen, int32_t count, const dc_camera* camera,
                                      const dc_orientation_settings* settings, dc_orientation_result* out,
                                      dc_target_residual* out_residuals);

/* ------------------------------------------------------------------------------------ */
/* Framing evaluation (framing)                                                         */
/* ------------------------------------------------------------------------------------ */

/* Framing metrics (the paper's three distances, each 0 when matching, 2 when opposite). */
typedef struct dc_framed_target {
  dc_vec3 position; /* metres, world frame: the point framed */
  double radius;    /* metres, > 0: its image is the target's size */
  double yaw;       /* facing, radians (0 faces +Y) */
} dc_framed_target;

typedef struct dc_framing_spec {
  dc_vec2 screen;        /* wanted normalised screen position */
  double screen_size;    /* wanted angular diameter / vertical FOV, > 0 (about image diameter / screen height) */
  double view_azimuth;   /* radians: 0 seen from the front, > 0 from the target's left */
  double view_elevation; /* radians, |e| <= pi/2: > 0 seen from above */
} dc_framing_spec;

typedef struct dc_framing_target_metrics {
  dc_vec2 screen;
  double screen_size;                  /* angular diameter / vertical FOV, actual */
  double view_azimuth, view_elevation; /* radians, actual */
  double position_distance, size_distance, view_distance; /* each in [0, 2] */
  int32_t on_screen;  /* 1 inside the frustum */
  int32_t unoccluded; /* 1 visible, 0 hidden by the scene, -1 not tested (no scene loaded) */
} dc_framing_target_metrics;

typedef struct dc_framing_metrics {
  double position, screen_size, view_angle; /* mean distances over targets, each in [0, 2] */
} dc_framing_metrics;

/* Evaluates a framing of count >= 1 targets from pose. Occlusion uses the loaded scene (static
 * mesh and obstacles) when there is one. out_per_target: count entries, may be NULL. */
DC_API dc_status dc_framing_evaluate(dc_context* ctx, const dc_camera* camera, const dc_drone_pose* pose,
                                     const dc_framed_target* targets, const dc_framing_spec* specs, int32_t count,
                                     dc_framing_metrics* out, dc_framing_target_metrics* out_per_target);

/* ------------------------------------------------------------------------------------ */
/* Through-the-lens manipulators (manipulate)                                           */
/* ------------------------------------------------------------------------------------ */

/* Paper section 5 (docs/manipulators.md). A manipulation is a pure function of the pose the
 * interaction started from (start), the wanted feature value and the loaded scene; previous
 * (the last output, = start at the first step) only steers push/pull collision avoidance.
 * Manipulating back to the start's features gives back the start pose. */
typedef enum dc_manipulation_kind {
  DC_MANIP_VIEW_ANGLE = 0,  /* value = (d_phi, d_theta) added to the start's DTS angles */
  DC_MANIP_POSITION = 1,    /* value = new screen position of the selected target (other kept) */
  DC_MANIP_DOLLY = 2,       /* value.x = new size / start size of the selected target, > 0 */
  DC_MANIP_FORWARD = 3,     /* value.x metres along the horizontal heading */
  DC_MANIP_LEFT = 4,        /* value.x metres to the camera's left, horizontal */
  DC_MANIP_UP = 5,          /* value.x metres along world Z */
  DC_MANIP_PAN = 6,         /* value.x radians of yaw (positive turns left) */
  DC_MANIP_TILT = 7,        /* value.x radians added to the view tilt (clamped to the interval) */
  DC_MANIP_GIMBAL_TILT = 8, /* value.x absolute gimbal tilt, radians; the selected target keeps
                               its screen position and distance (the drone moves on an arc) */
  DC_MANIPULATION_KIND_FORCE32 = 0x7fffffff
} dc_manipulation_kind;

/* A hovering drone's pose: roll and pitch are 0 by construction. */
typedef struct dc_manipulation_pose {
  dc_vec3 position; /* metres, world frame */
  double yaw;       /* radians, 0 looks +Y, positive turns left */
  double tilt;      /* radians, gimbal tilt, positive looks up */
} dc_manipulation_pose;

typedef struct dc_manipulation {
  int32_t size;           /* sizeof(dc_manipulation) */
  int32_t kind;           /* dc_manipulation_kind; default DC_MANIP_DOLLY (value 1: no change) */
  int32_t target_count;   /* 0, 1 or 2 (A, B); view angle, position and dolly need >= 1; default 0 */
  int32_t selected;       /* index in targets of the manipulated target; default 0 */
  dc_vec3 targets[2];     /* metres, world frame; the first target_count are used */
  double safety_distance; /* d_s, metres, > 0: never closer to a target; default 1 */
  double drone_radius;    /* metres, >= 0: the drone's sphere against geometry; default 0.3 */
  double fov_h;           /* horizontal field of view, radians, in (0, pi); default pi/2 */
  double aspect;          /* width / height, > 0; default 16/9 */
  double tilt_min;        /* gimbal tilt interval, radians, -pi/2 <= min <= max <= pi/2; */
  double tilt_max;        /* default [-pi/2, pi/2]; a fixed camera is [0, 0] */
  dc_manipulation_pose start;    /* pose when the interaction began */
  dc_manipulation_pose previous; /* pose before this step (= start at the first step) */
  dc_vec2 value;          /* see dc_manipulation_kind; default (1, 0) */
} dc_manipulation;

DC_API dc_manipulation dc_default_manipulation(void);

typedef struct dc_manipulation_result {
  int32_t size;          /* sizeof(dc_manipulation_result), set by the caller */
  int32_t moved;         /* 1 if pose differs from previous */
  int32_t pushed;        /* 1 if push/pull slid the wanted viewpoint to a free point */
  int32_t blocked;       /* 1 if no free viewpoint was found: pose = previous */
  int32_t exact;         /* 1 if the features are met exactly (no alpha or tilt clamp) */
  int32_t control_space; /* position manipulator: dc_camera_region of the search curve; else -1 */
  dc_manipulation_pose pose; /* the new pose: free, inside the bounds, >= d_s from the targets */
} dc_manipulation_result;

/* Applies one manipulation against the loaded scene (static mesh, obstacles, floor, ceiling).
 * A blocked manipulation is not an error: it returns DC_OK with out->blocked = 1 and
 * out->pose = m->previous. On error out->pose is m->previous as given (when m is not NULL). */
DC_API dc_status dc_manipulate(dc_context* ctx, const dc_manipulation* m, dc_manipulation_result* out);
/* Short English name of a dc_manipulation_kind ("dolly", ...), "unknown" otherwise; static storage. */
DC_API const char* dc_manipulation_kind_name(int32_t kind);

/* ------------------------------------------------------------------------------------ */
/* Roadmap inspection and planners (roadmap, plan)                                      */
/* ------------------------------------------------------------------------------------ */

typedef struct dc_sphere { dc_vec3 centre; double radius; } dc_sphere;  /* metres, world frame */
typedef struct dc_portal {
  dc_vec3 centre;    /* metres, world frame */
  dc_vec3 normal;    /* unit, from sphere_a to sphere_b */
  double radius;     /* metres; 0 for inserted start/goal points */
  int32_t sphere_a;  /* sphere indices; -1 for inserted points */
  int32_t sphere_b;
} dc_portal;
typedef struct dc_roadmap_edge { int32_t a, b, sphere; } dc_roadmap_edge;  /* node indices, a < b */

/* Copy-out arrays: *count receives the number available; if capacity is smaller the call
 * returns DC_ERROR_CAPACITY and copies nothing. out may be NULL with capacity 0 to ask the count. */
DC_API dc_status dc_roadmap_get_spheres(dc_context* ctx, dc_sphere* out, int32_t capacity, int32_t* count);
DC_API dc_status dc_roadmap_get_nodes(dc_context* ctx, dc_portal* out, int32_t capacity, int32_t* count);
DC_API dc_status dc_roadmap_get_edges(dc_context* ctx, dc_roadmap_edge* out, int32_t capacity, int32_t* count);
/* Node flags at the last update: bit 0 blocked (obstacle or region), bit 1 unreachable. */
DC_API dc_status dc_roadmap_get_node_flags(dc_context* ctx, int32_t* out, int32_t capacity, int32_t* count);
/* Fraction in [0,1] of unobstructed rays between two spheres (static geometry only); traced
   on first use (visibility is computed on demand, by row, and cached with the roadmap). */
DC_API dc_status dc_roadmap_sphere_visibility(dc_context* ctx, int32_t sphere_a, int32_t sphere_b, double* out);

typedef enum dc_plan_metric {
  DC_METRIC_TAU = 0,       /* paper 6.1: [1 + w_o O] D_tau in (alpha, phi, theta, z) */
  DC_METRIC_EUCLIDEAN = 1, /* Oskam et al.: [1 + w_o O] metres */
  DC_PLAN_METRIC_FORCE32 = 0x7fffffff
} dc_plan_metric;

typedef struct dc_drone_motion {
  int32_t enabled;          /* 1: tag nodes the drone cannot reach for this plan; default 0 */
  dc_vec3 velocity;         /* m/s, world frame (position is the plan's start) */
  double max_speed;         /* m/s, > 0; default 3 */
  double max_acceleration;  /* m/s^2, > 0; default 2 */
} dc_drone_motion;

typedef struct dc_framing_plan_request {
  int32_t size;              /* sizeof(dc_framing_plan_request) */
  int32_t metric;            /* dc_plan_metric; default DC_METRIC_TAU */
  dc_vec3 start;             /* drone centre, metres, world frame */
  dc_vec3 goal;
  int32_t target_count;      /* 1 or 2; default 2 */
  dc_vec3 target_a;          /* metres, world frame */
  dc_vec3 target_b;          /* unused with one target */
  double target_yaw;         /* one target: facing, radians (0 faces +Y) */
  double safety_distance;    /* d_S, metres, > 0; default 1 */
  double occlusion_weight;   /* w_o in [0,1]; default 0.5 */
  dc_drone_motion motion;
  int32_t max_expansions;    /* >= 1; default 500000 */
} dc_framing_plan_request;

DC_API dc_framing_plan_request dc_default_framing_plan_request(void);

typedef struct dc_sketch_plan_request {
  int32_t size;              /* sizeof(dc_sketch_plan_request) */
  double resample_step;      /* metres between resampled sketch points, > 0; default 1 */
  int32_t window;            /* W: index advance per edge, 1..1000; default 6 */
  dc_drone_motion motion;    /* position is the sketch's first point */
  int32_t max_expansions;    /* >= 1; default 2000000 */
} dc_sketch_plan_request;

DC_API dc_sketch_plan_request dc_default_sketch_plan_request(void);

/* A planned polyline. The arrays are owned by ctx and valid until the next plan of the same
 * kind, the next dc_roadmap_build or dc_context_destroy. */
typedef struct dc_plan_result {
  int32_t size;                 /* sizeof(dc_plan_result), set by the caller */
  int32_t status;               /* dc_plan_status */
  int32_t point_count;
  double cost;                  /* in the planner's metric */
  double length;                /* metres */
  int32_t expansions;           /* A* expansions */
  const dc_vec3* points;        /* point_count drone centres, metres, world frame */
  const dc_portal* portals;     /* point_count: the portal at each point (radius 0 at inserted endpoints) */
  const int32_t* nodes;         /* point_count roadmap node indices; -1 start, -2 goal */
  const int32_t* sketch_index;  /* sketch plans: resampled sketch index per point; NULL for framing */
} dc_plan_result;

/* Framing mode: shortest path from start to goal around static geometry and current obstacles.
 * A status that is not EXACT is not an error: the call returns DC_OK with out->status set. */
DC_API dc_status dc_plan_framing(dc_context* ctx, const dc_framing_plan_request* request, dc_plan_result* out);
/* Sketch mode: the collision-free roadmap path closest to the polyline (points with their
 * heights as z, metres, world frame; count >= 2). Loops in the sketch are kept. */
DC_API dc_status dc_plan_sketch(dc_context* ctx, const dc_vec3* points, int32_t count,
                                const dc_sketch_plan_request* request, dc_plan_result* out);

typedef enum dc_path_kind { DC_PATH_FRAMING = 0, DC_PATH_SKETCH = 1, DC_PATH_KIND_FORCE32 = 0x7fffffff } dc_path_kind;
/* Re-checks the last path of that kind against current obstacles and regions: *out_valid = 1
 * if still safe, else 0 and *out_first_bad_segment = i (points i..i+1). out_first_bad_segment may be NULL. */
DC_API dc_status dc_plan_check(dc_context* ctx, int32_t kind, int32_t* out_valid, int32_t* out_first_bad_segment);
/* Short English name of a dc_plan_status ("exact", "no path", ...); static storage. */
/* Short English name of a dc_plan_status ("exact", "no path", ...), "unknown" for any other
 * value; static storage. */
DC_API const char* dc_plan_status_name(int32_t status);

/* ------------------------------------------------------------------------------------ */
/* Trajectories (trajectory)                                                            */
/* ------------------------------------------------------------------------------------ */

/* Trajectories: C4 piecewise quintic curves through a planner's key points, each interior key
 * point free inside its portal disk, minimising the integral of squared jerk (paper 6.3),
 * then re-timed so speed and acceleration stay within the limits. A trajectory is owned by
 * the context until dc_trajectory_destroy (or dc_context_destroy). */
typedef struct dc_trajectory_id { int32_t index; uint32_t generation; } dc_trajectory_id;
static const dc_trajectory_id DC_NULL_TRAJECTORY_ID = DC_NULL_ID;

/* Key points move inside dc_portal disks (declared with the roadmap: a plan result's portals
 * go straight in): centre (metres, world frame), normal (non-zero, need not be unit), radius
 * (metres, >= 0; 0 pins the point); sphere_a / sphere_b are ignored here. */

/* Both solve the same banded problem to the same optimum (within 1e-8 in jerk, tested). */
typedef enum dc_smooth_solver {
  DC_SMOOTH_SOLVER_INTERIOR_POINT = 0, /* default: band Cholesky interior point, the fastest */
  DC_SMOOTH_SOLVER_IPOPT = 1,          /* Ipopt (MUMPS), the reference */
  DC_SMOOTH_SOLVER_FORCE32 = 0x7fffffff
} dc_smooth_solver;

typedef struct dc_trajectory_settings {
  int32_t size;             /* sizeof(dc_trajectory_settings) */
  double max_speed;         /* m/s, > 0; default 3 */
  double max_acceleration;  /* m/s^2, > 0; default 1.5 (below g tan 12 deg, what an AR.Drone can do) */
  double nominal_speed;     /* m/s, > 0; cruise speed turning segment lengths into durations; default 1.5 */
  double min_segment_time;  /* s, > 0; default 0.2 */
  int32_t optimise;         /* 1: move key points within portals (default); 0: interpolate only */
  int32_t max_iterations;   /* solver iterations, 1..100000; default 100 */
  double tolerance;         /* relative tolerance on the O(1)-scaled objective (Ipopt's tol), > 0; default 1e-6 */
  dc_vec3 start_velocity;     /* m/s at the first key point; default 0 (start at rest). A drone
                                 replanning in flight passes its own so the curve leaves the way
                                 it flies; |v| <= max_speed */
  dc_vec3 start_acceleration; /* m/s^2 at the first key point; default 0; |a| <= max_acceleration */
  int32_t solver;             /* dc_smooth_solver; default DC_SMOOTH_SOLVER_INTERIOR_POINT */
} dc_trajectory_settings;

DC_API dc_trajectory_settings dc_default_trajectory_settings(void);

/* Smooths count >= 2 key points (world frame). portals: NULL (no freedom) or count entries, the
 * first and last ignored (the ends are fixed); each interior key point must lie in its disk.
 * The curve starts with settings->start_velocity / start_acceleration (default: at rest) and
 * ends at rest. *out_id receives the new trajectory. */
DC_API dc_status dc_trajectory_smooth(dc_context* ctx, const dc_vec3* key_points, const dc_portal* portals,
                                      int32_t count, const dc_trajectory_settings* settings,
                                      dc_trajectory_id* out_id);
DC_API dc_status dc_trajectory_destroy(dc_context* ctx, dc_trajectory_id id);
/* 1 if id names a live trajectory of ctx, else 0. */
DC_API int32_t dc_trajectory_is_valid(const dc_context* ctx, dc_trajectory_id id);

typedef struct dc_trajectory_info {
  int32_t size;                /* sizeof(dc_trajectory_info), set by the caller */
  int32_t status;              /* dc_smooth_status */
  int32_t retimed;             /* 1 if sections were slowed to respect the limits */
  int32_t segment_count;
  int32_t iterations;          /* solver iterations */
  double duration;             /* s */
  double length;               /* m, arc length */
  double jerk_interpolating;   /* m^2/s^5: jerk integral through the given key points, allocated times */
  double jerk_optimised;       /* same through the optimised key points (<= jerk_interpolating) */
  double slowdown;             /* final duration / allocated duration (1 when not re-timed) */
  double peak_speed;           /* m/s, sampled, final curve */
  double peak_acceleration;    /* m/s^2, sampled, final curve */
} dc_trajectory_info;

DC_API dc_status dc_trajectory_get_info(dc_context* ctx, dc_trajectory_id id, dc_trajectory_info* out);

/* The curve and its derivatives at time t (s, clamped to [0, duration]); world frame. */
typedef struct dc_trajectory_sample {
  double t;
  dc_vec3 position;      /* m */
  dc_vec3 velocity;      /* m/s */
  dc_vec3 acceleration;  /* m/s^2 */
  dc_vec3 jerk;          /* m/s^3 */
  dc_vec3 snap;          /* m/s^4 */
} dc_trajectory_sample;

DC_API dc_status dc_trajectory_evaluate(dc_context* ctx, dc_trajectory_id id, double t, dc_trajectory_sample* out);
/* count >= 2 samples evenly spaced in time from 0 to the duration, into out[count]. */
DC_API dc_status dc_trajectory_sample_uniform(dc_context* ctx, dc_trajectory_id id, int32_t count,
                                              dc_trajectory_sample* out);
/* The key points the curve passes through (optimised) and their times (s). *out_count receives
 * segment_count + 1; DC_ERROR_CAPACITY if capacity is smaller. out_times may be NULL. */
DC_API dc_status dc_trajectory_get_key_points(dc_context* ctx, dc_trajectory_id id, dc_vec3* out_points,
                                              double* out_times, int32_t capacity, int32_t* out_count);


/* ------------------------------------------------------------------------------------ */
/* Time-free follower (trajectory)                                                      */
/* ------------------------------------------------------------------------------------ */

/* Time-free following (paper 6.4): the caller drives the speed along the curve; each step
 * tracks the curve point closest to the drone (only forward) and returns the goal ahead. A
 * follower keeps its trajectory alive even if the trajectory id is destroyed. */
typedef struct dc_follower_id { int32_t index; uint32_t generation; } dc_follower_id;
static const dc_follower_id DC_NULL_FOLLOWER_ID = DC_NULL_ID;

typedef enum dc_follow_input {
  DC_FOLLOW_ACCELERATION = 0, /* input: acceleration along the path, m/s^2 */
  DC_FOLLOW_SPEED = 1,        /* input: desired speed along the path, m/s */
  DC_FOLLOW_INPUT_FORCE32 = 0x7fffffff
} dc_follow_input;

typedef struct dc_follower_settings {
  int32_t size;             /* sizeof(dc_follower_settings) */
  double max_speed;         /* m/s, > 0, clamp on the input speed; default 1.5 */
  double max_acceleration;  /* m/s^2, > 0, clamp on the input acceleration, and on the
                               centripetal one: bends are taken at sqrt(max_acceleration /
                               curvature) at most, braked for in time; default 1 */
  double search_window;     /* m ahead of the last closest point searched; default 2 */
  double max_lead;          /* m the goal may run ahead of the closest point; default 1 */
  double initial_speed;     /* m/s along the path at its start, >= 0 (clamped to max_speed);
                               default 0. A drone taking up a new curve in flight passes its
                               speed along the curve's start tangent, so it does not brake. */
} dc_follower_settings;

DC_API dc_follower_settings dc_default_follower_settings(void);

typedef struct dc_follow_goal {
  dc_vec3 position;      /* m, world frame, on the curve */
  dc_vec3 velocity;      /* m/s (feed-forward for dc_controller_step) */
  dc_vec3 acceleration;  /* m/s^2 */
  double closest_u;      /* m, arc length of the curve point closest to the drone */
  double goal_u;         /* m, arc length of the goal */
  double speed;          /* m/s along the path after clamping */
  double length;         /* m, total arc length */
  int32_t finished;      /* 1 once the goal reached the end and stopped */
} dc_follow_goal;

DC_API dc_status dc_follower_create(dc_context* ctx, dc_trajectory_id trajectory, const dc_follower_settings* settings,
                                    dc_follower_id* out_id);
/* dt > 0 (s); drone_position: m, world frame; input per mode (dc_follow_input). */
DC_API dc_status dc_follower_step(dc_context* ctx, dc_follower_id id, double dt, dc_vec3 drone_position,
                                  double input, int32_t mode, dc_follow_goal* out_goal);
DC_API dc_status dc_follower_destroy(dc_context* ctx, dc_follower_id id);
/* 1 if id names a live follower of ctx, else 0. */
DC_API int32_t dc_follower_is_valid(const dc_context* ctx, dc_follower_id id);

/* ------------------------------------------------------------------------------------ */
/* Tracking controller (control)                                                        */
/* ------------------------------------------------------------------------------------ */

/* LQR tracking controller for an AR.Drone 2.0-like quadrotor (paper 6.4), settings in
 * dc_controller_settings (above, with the drones). Stateless per call; gains are solved from
 * the discrete Riccati equation when the settings change and cached. */
/* What the drone should do now: typically dc_trajectory_evaluate at the current time, or a
 * dc_follow_goal (jerk zero). yaw in dronecine's convention; gimbal_tilt rad, > 0 looks up. */
typedef struct dc_reference {
  dc_vec3 position, velocity, acceleration, jerk;
  double yaw, yaw_rate;
  double gimbal_tilt;
} dc_reference;

DC_API dc_status dc_controller_step(dc_context* ctx, const dc_controller_settings* settings,
                                    const dc_drone_state* state, const dc_reference* reference, dc_command* out);
#ifdef __cplusplus
}
#endif
#endif /* DRONECINE_H */