#pragma once
// The exception firewall and argument checks shared by every api/*.cpp file. Nothing thrown
// inside the core ever leaves a dc_ function: it becomes a status and a sentence.
#include <cmath>
#include <new>
#include <string>

#include "api/context.hpp"
#include "common/error.hpp"
#include "geometry/types.hpp"
#include "scene/reach.hpp"

namespace dronecine::api {

using dronecine::fail;
using dronecine::Status;

template <typename F>
dc_status guarded(dc_context* ctx, const char* fn, F&& body) {
  if (!ctx) return DC_ERROR_NULL_ARGUMENT;
  try {
    body();
    return DC_OK;
  } catch (const Error& e) {
    return ctx->record(static_cast<dc_status>(e.status()), std::string(fn) + ": " + e.what());
  } catch (const std::bad_alloc&) {
    return ctx->record(DC_ERROR_INTERNAL, std::string(fn) + ": out of memory");
  } catch (const std::exception& e) {
    return ctx->record(DC_ERROR_INTERNAL, std::string(fn) + ": internal error: " + e.what());
  } catch (...) {
    return ctx->record(DC_ERROR_INTERNAL, std::string(fn) + ": unknown internal error");
  }
}

template <typename T>
void require(const T* p, const char* name) {
  if (!p) fail(Status::NullArgument, name, " is NULL");
}

// The header's `size` rule: every struct with a size field carries its sizeof both ways.
// The sentence names the struct type, so a caller mixing up two structs sees which one.
#define DC_SIZED_STRUCTS(X)                                                                              \
  X(dc_scene_settings) X(dc_scene_info) X(dc_obstacle_desc) X(dc_roadmap_settings) X(dc_roadmap_stats) \
  X(dc_controller_settings) X(dc_drone_settings) X(dc_view_request) X(dc_framing_info)                  \
  X(dc_coordination_stats) X(dc_camera) X(dc_orientation_settings) X(dc_manipulation)                  \
  X(dc_manipulation_result) X(dc_framing_plan_request) X(dc_sketch_plan_request) X(dc_plan_result)     \
  X(dc_trajectory_settings) X(dc_trajectory_info) X(dc_follower_settings) X(dc_safety_settings)
#define DC_STRUCT_NAME(T) \
  inline const char* struct_name(const T*) { return #T; }
DC_SIZED_STRUCTS(DC_STRUCT_NAME)
#undef DC_STRUCT_NAME

// Input structs come from their dc_default_*() function; output structs get size from the caller.
template <typename T>
void require_settings(const T* p, const char* name) {
  require(p, name);
  if (p->size != static_cast<int32_t>(sizeof(T)))
    fail(Status::BadSettings, name, "->size is ", p->size, " but sizeof(", struct_name(p), ") is ", sizeof(T),
         ": take input structs from their dc_default_* function and set size = sizeof on output structs");
}

inline void require_finite(double v, const char* name) {
  if (!std::isfinite(v)) fail(Status::InvalidArgument, name, " is not finite (", v, ")");
}

// Every vector a caller hands in (positions, velocities, directions): finite, and within
// scene::kMaxCoordinate per component, the reach of the float geometry the scene queries use.
inline geometry::Vec3 to_vec(const dc_vec3& v, const char* name) {
  if (!(std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z)))
    fail(Status::InvalidArgument, name, " is not finite (", v.x, ", ", v.y, ", ", v.z, ")");
  const double m = scene::kMaxCoordinate;
  if (!(std::abs(v.x) <= m && std::abs(v.y) <= m && std::abs(v.z) <= m))
    fail(Status::InvalidArgument, name, " (", v.x, ", ", v.y, ", ", v.z, ") has a component beyond +-", m,
         " (metres or m/s): far outside any scene");
  return {v.x, v.y, v.z};
}
inline dc_vec3 from_vec(const geometry::Vec3& v) { return {v.x(), v.y(), v.z()}; }

inline scene::Scene& require_scene(dc_context* ctx) {
  if (!ctx->scene) fail(Status::NoScene, "no scene is loaded (call dc_scene_load_file or dc_scene_load_arrays first)");
  return *ctx->scene;
}

}  // namespace dronecine::api
