// The director's settings (synchronous or worker planning, its tuning numbers) and its
// planning counters.
#include <cmath>

#include "api/firewall.hpp"

using namespace dronecine;
using namespace dronecine::api;

namespace {

dc_director_settings to_c(const director::DirectorSettings& d) {
  dc_director_settings s{};
  s.size = sizeof(dc_director_settings);
  s.synchronous = d.synchronous ? 1 : 0;
  s.planner_threads = d.planner_threads;
  s.replan_distance = d.replan_distance;
  s.min_replan_interval = d.min_replan_interval;
  s.framing_speed_fraction = d.framing_speed_fraction;
  s.end_capture = d.end_capture;
  s.exclusion_time = d.exclusion_time;
  s.drone_clearance = d.drone_clearance;
  s.fallback_grace = d.fallback_grace;
  s.coordination_tolerance = d.coordination_tolerance;
  s.fallback_region_margin = d.fallback_region_margin;
  s.lead_in_min_distance = d.lead_in_min_distance;
  s.max_screen_x = d.max_screen_x;
  s.single_target_screen_y = d.single_target_screen_y;
  s.standby_screen_x = d.standby_screen_x;
  s.frustum_far_clip = d.frustum_far_clip;
  s.drone_prediction = d.drone_prediction;
  s.plan_from_motion = d.plan_from_motion ? 1 : 0;
  s.anticipation_horizon = d.anticipation_horizon;
  return s;
}

director::DirectorSettings from_c(const dc_director_settings& s) {
  if (s.synchronous != 0 && s.synchronous != 1)
    fail(Status::InvalidArgument, "synchronous must be 0 or 1, got ", s.synchronous);
  if (s.plan_from_motion != 0 && s.plan_from_motion != 1)
    fail(Status::InvalidArgument, "plan_from_motion must be 0 or 1, got ", s.plan_from_motion);
  director::DirectorSettings d;
  d.synchronous = s.synchronous == 1;
  d.planner_threads = s.planner_threads;
  d.replan_distance = s.replan_distance;
  d.min_replan_interval = s.min_replan_interval;
  d.framing_speed_fraction = s.framing_speed_fraction;
  d.end_capture = s.end_capture;
  d.exclusion_time = s.exclusion_time;
  d.drone_clearance = s.drone_clearance;
  d.fallback_grace = s.fallback_grace;
  d.coordination_tolerance = s.coordination_tolerance;
  d.fallback_region_margin = s.fallback_region_margin;
  d.lead_in_min_distance = s.lead_in_min_distance;
  d.max_screen_x = s.max_screen_x;
  d.single_target_screen_y = s.single_target_screen_y;
  d.standby_screen_x = s.standby_screen_x;
  d.frustum_far_clip = s.frustum_far_clip;
  d.drone_prediction = s.drone_prediction;
  d.plan_from_motion = s.plan_from_motion == 1;
  d.anticipation_horizon = s.anticipation_horizon;
  return d;
}

}  // namespace

extern "C" {

DC_API dc_director_settings dc_default_director_settings(void) { return to_c(director::DirectorSettings{}); }

DC_API dc_status dc_director_set_settings(dc_context* ctx, const dc_director_settings* settings) {
  return guarded(ctx, "dc_director_set_settings", [&] {
    require_settings(settings, "settings");
    ctx->director.set_settings(from_c(*settings));
  });
}

DC_API dc_status dc_director_get_settings(dc_context* ctx, dc_director_settings* out) {
  return guarded(ctx, "dc_director_get_settings", [&] {
    require_settings(out, "out");
    *out = to_c(ctx->director.settings());
  });
}

DC_API dc_status dc_director_get_planning_stats(dc_context* ctx, dc_planning_stats* out) {
  return guarded(ctx, "dc_director_get_planning_stats", [&] {
    require_settings(out, "out");
    const auto& s = ctx->director.planning_stats();
    out->pending = s.pending;
    out->requested = s.requested;
    out->adopted = s.adopted;
    out->superseded = s.superseded;
    out->discarded = s.discarded;
  });
}

DC_API dc_status dc_director_wait_for_plans(dc_context* ctx, double timeout_seconds) {
  return guarded(ctx, "dc_director_wait_for_plans", [&] {
    if (!(timeout_seconds > 0 && std::isfinite(timeout_seconds)))
      fail(Status::InvalidArgument, "timeout_seconds must be > 0 and finite, got ", timeout_seconds);
    if (!ctx->director.wait_for_plans(timeout_seconds))
      fail(Status::NotReady, "plans were still running on the workers after ", timeout_seconds, " s");
  });
}

}  // extern "C"
