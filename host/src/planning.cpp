#include "planning.hpp"

namespace host {

void add_planning_options(CLI::App& app, PlanningOption& o, const std::string& default_mode) {
  o.mode = default_mode;
  app.add_option("--planning", o.mode,
                 "sync: plan inside each step (deterministic); async: plan on worker threads, steps never wait; "
                 "lockstep: plan on worker threads and wait for them before each step (the asynchronous path, repeatable)")
      ->check(CLI::IsMember({"sync", "async", "lockstep"}))
      ->capture_default_str();
  app.add_option("--planner-threads", o.threads, "worker threads for --planning async")
      ->check(CLI::Range(1, 16))
      ->capture_default_str();
  app.add_flag("--plan-from-motion", o.from_motion,
               "replans start with the drone's velocity and acceleration (smoother turns, tracking error halved; "
               "framing error higher in the sample scenarios, docs/trajectory.md)");
}

void apply_planning(const Context& ctx, const PlanningOption& o) {
  if (o.mode != "sync" && o.mode != "async" && o.mode != "lockstep")
    throw HostError("--planning must be sync, async or lockstep, got '" + o.mode + "'");
  dc_director_settings s = dc_default_director_settings();
  ctx.check(dc_director_get_settings(ctx.get(), &s), "dc_director_get_settings");
  s.synchronous = o.mode == "sync" ? 1 : 0;
  s.planner_threads = o.threads;
  s.plan_from_motion = o.from_motion ? 1 : 0;
  ctx.check(dc_director_set_settings(ctx.get(), &s), "dc_director_set_settings");
}

void apply_scenario_director(const Context& ctx, const nlohmann::json& doc) {
  if (!doc.contains("director")) return;
  const auto& j = doc["director"];
  if (!j.is_object()) throw HostError("scenario \"director\" must be an object, got " + j.dump());
  if (!j.contains("anticipation_horizon")) return;
  if (!j["anticipation_horizon"].is_number())
    throw HostError("scenario \"director.anticipation_horizon\" must be a number of seconds, got " + j["anticipation_horizon"].dump());
  dc_director_settings s = dc_default_director_settings();
  ctx.check(dc_director_get_settings(ctx.get(), &s), "dc_director_get_settings");
  s.anticipation_horizon = j["anticipation_horizon"].get<double>();
  ctx.check(dc_director_set_settings(ctx.get(), &s), "scenario \"director.anticipation_horizon\"");
}

void add_anticipation_option(CLI::App& app, double& horizon) {
  app.add_option("--anticipation", horizon,
                 "seconds: plan framing goals for the targets predicted this far ahead at most (their time to arrive); "
                 "0 off; default: the scenario's director.anticipation_horizon, else the library's")
      ->check(CLI::Range(0.0, 10.0));
}

void apply_anticipation(const Context& ctx, double horizon) {
  if (horizon < 0) return;  // not given (the option's range refuses negative values)
  dc_director_settings s = dc_default_director_settings();
  ctx.check(dc_director_get_settings(ctx.get(), &s), "dc_director_get_settings");
  s.anticipation_horizon = horizon;
  ctx.check(dc_director_set_settings(ctx.get(), &s), "--anticipation");
}

}  // namespace host
