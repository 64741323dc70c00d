/* dronecine.h: the whole public interface of libdronecine, a flat C ABI.
 *
 * Conventions (see DESIGN.md):
 * - Units: metres, seconds, radians unless a name ends in _deg. World frame: right-handed,
 *   Z up. A camera with yaw 0 and tilt 0 looks along +Y, +X is screen right.
 * - Every call returns dc_status (DC_OK = 0). On failure dc_last_error(ctx) holds a sentence
 *   naming the bad argument and its value. No exception ever crosses this boundary, and the
 *   context stays usable after any error.
 * - Settings structs come from dc_default_*(); their first field `size` must equal
 *   sizeof(struct); a struct that did not come from its default function is refused.
 * - Ids are small values with a generation: a stale id is an error, never another object.
 *   An all-zero id is "none".
 * - Threading: one context is used by one thread at a time; different contexts are independent.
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

/* Bumped whenever a struct layout or a signature changes. Wrappers refuse a mismatch. */
#define DC_ABI_VERSION 1

/* ------------------------------------------------------------------------------------ */
/* Status and errors                                                                      */
/* ------------------------------------------------------------------------------------ */

typedef enum dc_status {
  DC_OK = 0,
  DC_ERROR_NULL_ARGUMENT = 1,    /* a required pointer was NULL */
  DC_ERROR_INVALID_ARGUMENT = 2, /* NaN, out of range, negative size, bad enum value */
  DC_ERROR_BAD_SETTINGS = 3,     /* settings struct not from dc_default_*() (size mismatch) */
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
/* Short English name of a status ("DC_ERROR_IO"); static storage. */
DC_API const char* dc_status_name(dc_status status);

/* Creates a context. *out receives it; release with dc_context_destroy. */
DC_API dc_status dc_context_create(dc_context** out);
/* Destroys a context and everything it owns. NULL is accepted and ignored. */
DC_API void dc_context_destroy(dc_context* ctx);
/* The first error recorded since the last call to dc_last_error, as a sentence, then cleared.
 * Returns "" when there is none. Valid until the next call on ctx. */
DC_API const char* dc_last_error(dc_context* ctx);
/* Status of the first error recorded since the last dc_last_error, without clearing it. */
DC_API dc_status dc_last_status(const dc_context* ctx);

/* ------------------------------------------------------------------------------------ */
/* Basic types                                                                            */
/* ------------------------------------------------------------------------------------ */

typedef struct dc_vec3 { double x, y, z; } dc_vec3;
typedef struct dc_vec2 { double x, y; } dc_vec2;

/* Progress of long work: fraction in [0,1] and a short phase name. Return non-zero to cancel.
 * Called on the calling thread. */
typedef int32_t (*dc_progress_fn)(double fraction, const char* phase, void* user);

/* ------------------------------------------------------------------------------------ */
/* Scene                                                                                  */
/* ------------------------------------------------------------------------------------ */

typedef enum dc_up_axis {
  DC_UP_Z = 0, /* the plugin's frame: nothing converted */
  DC_UP_Y = 1, /* Unity / glTF / BVH: (x, y, z) -> (x, -z, y) */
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

typedef struct dc_ray_hit {
  int32_t hit;        /* 1 if something was hit within max_distance */
  int32_t kind;       /* 0 static mesh, 1 dynamic obstacle, 2 scene bounds */
  double distance;    /* metres along the ray */
  dc_vec3 point;      /* world frame */
  dc_vec3 normal;     /* unit, facing the ray origin */
  int32_t primitive;  /* triangle index (kind 0) or obstacle index (kind 1); -1 otherwise */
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
/* Dynamic obstacles                                                                      */
/* ------------------------------------------------------------------------------------ */

typedef struct dc_obstacle_id { int32_t index; uint32_t generation; } dc_obstacle_id;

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
/* Moves an obstacle: new centre and yaw; shape and size stay. */
DC_API dc_status dc_obstacle_move(dc_context* ctx, dc_obstacle_id id, dc_vec3 centre, double yaw);
DC_API dc_status dc_obstacle_remove(dc_context* ctx, dc_obstacle_id id);
DC_API dc_status dc_obstacle_count(dc_context* ctx, int32_t* out_count);

/* ------------------------------------------------------------------------------------ */
/* Camera model, Drone Toric Space, feasible orientation, framing metrics (toric)       */
/* ------------------------------------------------------------------------------------ */

/* ------------------------------------------------------------------------------------ */
/* Through-the-lens manipulators (manipulate)                                           */
/* ------------------------------------------------------------------------------------ */

/* ------------------------------------------------------------------------------------ */
/* Roadmap and planners (roadmap, plan)                                                 */
/* ------------------------------------------------------------------------------------ */

/* ------------------------------------------------------------------------------------ */
/* Trajectories and control (trajectory, control)                                       */
/* ------------------------------------------------------------------------------------ */

/* ------------------------------------------------------------------------------------ */
/* Drones, targets, director and dc_step (director)                                     */
/* ------------------------------------------------------------------------------------ */

/* ------------------------------------------------------------------------------------ */
/* Multi-drone coordination (coordinate)                                                */
/* ------------------------------------------------------------------------------------ */

#ifdef __cplusplus
}
#endif
#endif /* DRONECINE_H */
