// dc_step with planning on worker threads, used as an engine would (only dronecine.h): the
// step that asks for a plan never carries it out, the drone holds or keeps its curve until
// the plan lands, a newer request supersedes an older one, nothing is lost, and destroying
// the context or removing a drone while its plan runs is safe. The synchronous setting plans
// inside dc_step and gives the same trajectory every time. Where the answer would depend on
// when a worker finishes, the test waits for the workers (dc_director_wait_for_plans), so
// its assertions are exact under any load; the racing schedules are kept where only the
// accounting is asserted.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <string>
#include <thread>
#include <vector>

#include "director_flight.hpp"
#include "dronecine/dronecine.h"

using namespace dctest;

TEST(DirectorAsync, SettingsRoundTripAndBadValuesAreRefusedByName) {
  Ctx ctx;
  auto s = dc_default_director_settings();
  EXPECT_EQ(s.size, static_cast<int32_t>(sizeof s));
  EXPECT_EQ(s.synchronous, 0) << "an engine's dc_step never waits by default";
  EXPECT_EQ(s.planner_threads, 1);
  EXPECT_DOUBLE_EQ(s.max_screen_x, 0.9);
  EXPECT_DOUBLE_EQ(s.frustum_far_clip, 40.0);
  s.replan_distance = 1.25;
  s.planner_threads = 3;
  EXPECT_EQ(s.plan_from_motion, 0) << "replans start at rest by default";
  s.plan_from_motion = 1;
  s.anticipation_horizon = 1.5;
  ASSERT_EQ(dc_director_set_settings(ctx.c, &s), DC_OK) << dc_last_error(ctx.c);
  dc_director_settings back{};
  back.size = sizeof back;
  ASSERT_EQ(dc_director_get_settings(ctx.c, &back), DC_OK);
  EXPECT_DOUBLE_EQ(back.replan_distance, 1.25);
  EXPECT_EQ(back.planner_threads, 3);
  EXPECT_EQ(back.plan_from_motion, 1);
  EXPECT_DOUBLE_EQ(back.anticipation_horizon, 1.5) << "the last field: the layout's end reaches the core";

  auto bad = s;
  bad.planner_threads = 0;
  EXPECT_EQ(dc_director_set_settings(ctx.c, &bad), DC_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(dc_last_error(ctx.c)).find("planner_threads"), std::string::npos);
  bad = s;
  bad.synchronous = 2;
  EXPECT_EQ(dc_director_set_settings(ctx.c, &bad), DC_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(dc_last_error(ctx.c)).find("synchronous"), std::string::npos);
  bad = s;
  bad.plan_from_motion = 2;
  EXPECT_EQ(dc_director_set_settings(ctx.c, &bad), DC_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(dc_last_error(ctx.c)).find("plan_from_motion"), std::string::npos);
  bad = s;
  bad.replan_distance = NAN;
  EXPECT_EQ(dc_director_set_settings(ctx.c, &bad), DC_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(dc_last_error(ctx.c)).find("replan_distance"), std::string::npos);
  for (const double h : {-0.1, 10.5, static_cast<double>(NAN)}) {
    bad = s;
    bad.anticipation_horizon = h;
    EXPECT_EQ(dc_director_set_settings(ctx.c, &bad), DC_ERROR_INVALID_ARGUMENT) << h;
    EXPECT_NE(std::string(dc_last_error(ctx.c)).find("anticipation_horizon"), std::string::npos);
  }
  bad = s;
  bad.size = 8;
  EXPECT_EQ(dc_director_set_settings(ctx.c, &bad), DC_ERROR_BAD_SETTINGS);
  dc_last_error(ctx.c);
  ASSERT_EQ(dc_director_get_settings(ctx.c, &back), DC_OK);
  EXPECT_EQ(back.planner_threads, 3) << "a refused struct changes nothing";
  EXPECT_EQ(dc_director_get_planning_stats(ctx.c, nullptr), DC_ERROR_NULL_ARGUMENT);
}

TEST(DirectorAsync, TheRequestingStepDoesNotPlanAndTheDroneHoldsUntilThePlanLands) {
  Ctx ctx;
  load_studio(ctx.c);
  auto s = two_shot(ctx.c);
  const auto v = view_of(s.a, s.b);
  ASSERT_EQ(dc_director_wait_for_plans(ctx.c, 1.0), DC_OK) << "nothing to wait for before the first request";
  ASSERT_EQ(dc_drone_request_framing(ctx.c, s.drone, &v), DC_OK);
  ASSERT_EQ(step(ctx.c, s.tracked), DC_OK) << dc_last_error(ctx.c);
  {
    const auto& o = output_of(ctx.c, s.drone);
    // Results of a worker are taken up at the start of a step, never inside the one that asked.
    EXPECT_EQ(o.plan_pending, 1);
    EXPECT_EQ(o.replanned, 0);
    EXPECT_EQ(o.planning_ms, 0.0);
    EXPECT_EQ(o.smoothing_ms, 0.0);
    EXPECT_LT(dist(o.goal, {7, 1.2, 1.4}), 1e-9) << "it holds where it is";
    EXPECT_EQ(stats(ctx.c).pending, 1);
  }
  // The plan has finished on the worker, but only a dc_step hands it over.
  wait_plans(ctx.c);
  EXPECT_EQ(stats(ctx.c).adopted, 0);
  ASSERT_EQ(step(ctx.c, s.tracked), DC_OK) << dc_last_error(ctx.c);
  {
    const auto& o = output_of(ctx.c, s.drone);
    EXPECT_EQ(o.plan_pending, 0);
    EXPECT_EQ(o.replanned, 1) << "the plan is taken up in the first step after it finished";
    EXPECT_EQ(o.replans, 1);
    EXPECT_GT(o.planning_ms + o.smoothing_ms, 0.0) << "the worker's time is reported with the plan";
    const auto st = stats(ctx.c);
    EXPECT_EQ(st.requested, 1);
    EXPECT_EQ(st.adopted, 1);
    EXPECT_EQ(st.pending, 0);
  }
  const dc_vec3* pts = nullptr;
  int32_t n = 0;
  ASSERT_EQ(dc_drone_get_path(ctx.c, s.drone, &pts, &n), DC_OK);
  ASSERT_GE(n, 2);
  EXPECT_LT(dist(pts[n - 1], output_of(ctx.c, s.drone).viewpoint), 1.0);
  fly(ctx.c, s.tracked);
  for (int k = 0; k < 150; ++k) {
    ASSERT_EQ(lockstep(ctx.c, s.tracked), DC_OK);
    fly(ctx.c, s.tracked);
  }
  EXPECT_LT(dist(s.tracked[0].state.position, output_of(ctx.c, s.drone).viewpoint), 0.5) << "it flew the plan";
  EXPECT_EQ(dc_director_wait_for_plans(ctx.c, 0.0), DC_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(dc_last_error(ctx.c)).find("timeout_seconds"), std::string::npos);
  EXPECT_EQ(dc_director_wait_for_plans(ctx.c, NAN), DC_ERROR_INVALID_ARGUMENT);
  dc_last_error(ctx.c);
}

// The older plan is overtaken whether it is still queued, running or already finished when
// the newer request comes: here it has finished (waited for) and is never taken up.
TEST(DirectorAsync, ANewerRequestSupersedesTheOlderPendingOne) {
  Ctx ctx;
  load_studio(ctx.c);
  auto s = two_shot(ctx.c);
  const auto first = view_of(s.a, s.b, 0.2);
  const auto second = view_of(s.a, s.b, 0.8);
  ASSERT_EQ(dc_drone_request_framing(ctx.c, s.drone, &first), DC_OK);
  ASSERT_EQ(step(ctx.c, s.tracked), DC_OK);
  const dc_vec3 first_view = output_of(ctx.c, s.drone).viewpoint;
  wait_plans(ctx.c);  // the first plan is done and waits to be handed over
  ASSERT_EQ(dc_drone_request_framing(ctx.c, s.drone, &second), DC_OK);
  ASSERT_EQ(step(ctx.c, s.tracked), DC_OK);
  const dc_vec3 second_view = output_of(ctx.c, s.drone).viewpoint;
  ASSERT_GT(dist(first_view, second_view), 1.0) << "the two requests want different places";
  {
    const auto& o = output_of(ctx.c, s.drone);
    EXPECT_EQ(o.replanned, 0) << "the first plan landed after the second request: dropped";
    EXPECT_EQ(o.plan_pending, 1) << "the second one is asked for";
    const auto st = stats(ctx.c);
    EXPECT_EQ(st.requested, 2);
    EXPECT_EQ(st.superseded, 1);
    EXPECT_EQ(st.adopted, 0);
  }
  ASSERT_EQ(lockstep(ctx.c, s.tracked), DC_OK);
  const auto st = stats(ctx.c);
  EXPECT_EQ(st.requested, 2);
  EXPECT_EQ(st.superseded, 1);
  EXPECT_EQ(st.adopted, 1);
  EXPECT_EQ(st.pending, 0);
  EXPECT_EQ(output_of(ctx.c, s.drone).replans, 1) << "only the second request's plan was flown";
  const dc_vec3* pts = nullptr;
  int32_t n = 0;
  ASSERT_EQ(dc_drone_get_path(ctx.c, s.drone, &pts, &n), DC_OK);
  ASSERT_GE(n, 2);
  EXPECT_LT(dist(pts[n - 1], second_view), dist(pts[n - 1], first_view)) << "the path goes to the newer viewpoint";
}

// Three drones, 4 m apart and not flown (so no dodge or path check asks for more plans than
// the requests), each re-asked every third step: 15 requests, 15 plans, in both the lockstep
// and the racing schedule.
class RequestRounds {
 public:
  explicit RequestRounds(dc_context* c) : c_(c) {
    EXPECT_EQ(dc_target_add(c, {6, 7, 1.6}, 0, &a_), DC_OK);
    EXPECT_EQ(dc_target_add(c, {8, 7, 1.6}, 0, &b_), DC_OK);
    const dc_vec3 starts[] = {{7, 1.2, 1.4}, {1.5, 1.5, 1.5}, {12.5, 1.5, 1.5}};
    for (const auto& p : starts) {
      dc_drone_id id{};
      const auto ds = dc_default_drone_settings();
      const auto st = at(p.x, p.y, p.z);
      EXPECT_EQ(dc_drone_add(c, &ds, &st, &id), DC_OK) << dc_last_error(c);
      tracked.push_back({id, st, 0});
    }
  }
  // Asks each drone for a new framing in turn, one step after each; lockstep waits for the
  // workers before every step.
  void run(bool in_lockstep) {
    const double thetas[] = {0.2, 0.5, 0.8, 0.35, 0.65};
    for (int round = 0; round < 5; ++round)
      for (size_t i = 0; i < tracked.size(); ++i) {
        const auto v = view_of(a_, b_, thetas[(round + i) % 5]);
        ASSERT_EQ(dc_drone_request_framing(c_, tracked[i].id, &v), DC_OK);
        last_view[i] = v;
        ASSERT_EQ(in_lockstep ? lockstep(c_, tracked) : step(c_, tracked), DC_OK) << dc_last_error(c_);
      }
  }
  std::vector<dc_tracked_drone> tracked;
  dc_view_request last_view[3]{};

 private:
  dc_context* c_;
  dc_target_id a_{}, b_{};
};

TEST(DirectorAsync, NoRequestIsLostInLockstep) {
  Ctx ctx;
  load_studio(ctx.c);
  RequestRounds r(ctx.c);
  r.run(true);
  ASSERT_EQ(lockstep(ctx.c, r.tracked), DC_OK);
  const auto st = stats(ctx.c);
  EXPECT_EQ(st.requested, 15);
  EXPECT_EQ(st.adopted, 15) << "each plan landed before its drone's next request";
  EXPECT_EQ(st.superseded, 0);
  EXPECT_EQ(st.discarded, 0);
  EXPECT_EQ(st.pending, 0);
  for (const auto& t : r.tracked)
    EXPECT_EQ(output_of(ctx.c, t.id).replans, 1) << "drone " << t.id.index;
}

TEST(DirectorAsync, NoRequestIsLostAcrossDronesAndThreads) {
  Ctx ctx;
  load_studio(ctx.c);
  set_synchronous(ctx.c, false, 2);
  RequestRounds r(ctx.c);
  r.run(false);
  // However the two workers and the steps interleaved, every request became exactly one job
  // that ends as taken up or overtaken, and each drone's last one was taken up.
  ASSERT_EQ(lockstep(ctx.c, r.tracked), DC_OK);
  const auto st = stats(ctx.c);
  EXPECT_EQ(st.requested, 15);
  EXPECT_EQ(st.requested, st.adopted + st.superseded);
  EXPECT_EQ(st.discarded, 0) << "no drone was removed or held";
  EXPECT_EQ(st.pending, 0);
  for (size_t i = 0; i < r.tracked.size(); ++i) {
    const auto& o = output_of(ctx.c, r.tracked[i].id);
    EXPECT_EQ(o.replans, 1) << "the last request of drone " << i << " was planned";
    const dc_vec3* pts = nullptr;
    int32_t n = 0;
    ASSERT_EQ(dc_drone_get_path(ctx.c, r.tracked[i].id, &pts, &n), DC_OK);
    ASSERT_GE(n, 2);
    EXPECT_LT(dist(pts[n - 1], o.viewpoint), 1.0) << "drone " << i << " flies to its last request's viewpoint";
  }
}

TEST(DirectorAsync, RemovingADroneOrHoldingWhileItsPlanRunsIsSafe) {
  Ctx ctx;
  load_studio(ctx.c);
  auto s = two_shot(ctx.c);
  const auto ds = dc_default_drone_settings();
  const auto st2 = at(5, 1.2, 1.4);
  dc_drone_id held{};
  ASSERT_EQ(dc_drone_add(ctx.c, &ds, &st2, &held), DC_OK);
  s.tracked.push_back({held, st2, 0});
  const auto v = view_of(s.a, s.b);
  ASSERT_EQ(dc_drone_request_framing(ctx.c, s.drone, &v), DC_OK);
  ASSERT_EQ(dc_drone_request_framing(ctx.c, held, &v), DC_OK);
  ASSERT_EQ(step(ctx.c, s.tracked), DC_OK);
  ASSERT_EQ(dc_drone_remove(ctx.c, s.drone), DC_OK);
  ASSERT_EQ(dc_drone_request_hold(ctx.c, held), DC_OK);
  s.tracked.erase(s.tracked.begin());
  // A new drone may take the removed one's slot: the late plan must not reach it.
  dc_drone_id newcomer{};
  const auto st3 = at(7, 1.2, 1.4);
  ASSERT_EQ(dc_drone_add(ctx.c, &ds, &st3, &newcomer), DC_OK);
  s.tracked.push_back({newcomer, st3, 0});
  for (int k = 0; k < 3; ++k) {
    ASSERT_EQ(lockstep(ctx.c, s.tracked), DC_OK);
    fly(ctx.c, s.tracked);
  }
  const auto st = stats(ctx.c);
  EXPECT_EQ(st.requested, 2);
  EXPECT_EQ(st.discarded, 2) << "both plans landed for nobody";
  EXPECT_EQ(st.adopted + st.superseded, 0);
  const auto& h = output_of(ctx.c, held);
  EXPECT_EQ(h.mode, DC_MODE_IDLE);
  EXPECT_EQ(h.replans, 0);
  EXPECT_LT(dist(h.goal, {5, 1.2, 1.4}), 1e-9) << "the held drone stays put (safety flags " << h.safety_flags
                                             << ", threat " << h.threat_kind << ")";
  dc_vec3 buf[4];
  int32_t written = -1;
  ASSERT_EQ(dc_drone_sample_trajectory(ctx.c, held, 4, buf, &written), DC_OK);
  EXPECT_EQ(written, 0) << "no curve was taken up after the hold";
  const auto& nc = output_of(ctx.c, newcomer);
  EXPECT_EQ(nc.mode, DC_MODE_IDLE);
  EXPECT_EQ(nc.replans, 0);
}

// Changing the thread count joins the workers: what they held is counted as discarded, and
// the drone that was waiting asks again under the new settings.
TEST(DirectorAsync, RestartingTheWorkersAccountsForEveryPlan) {
  Ctx ctx;
  load_studio(ctx.c);
  auto s = two_shot(ctx.c);
  const auto v = view_of(s.a, s.b);
  ASSERT_EQ(dc_drone_request_framing(ctx.c, s.drone, &v), DC_OK);
  ASSERT_EQ(step(ctx.c, s.tracked), DC_OK);
  set_synchronous(ctx.c, false, 2);
  auto st = stats(ctx.c);
  EXPECT_EQ(st.requested, 1);
  EXPECT_EQ(st.discarded, 1) << "queued, running or finished: dropped with the old workers";
  ASSERT_EQ(lockstep(ctx.c, s.tracked), DC_OK);
  ASSERT_EQ(lockstep(ctx.c, s.tracked), DC_OK);
  st = stats(ctx.c);
  EXPECT_EQ(st.requested, 2) << "asked again";
  EXPECT_EQ(st.adopted, 1);
  EXPECT_EQ(st.requested, st.adopted + st.superseded + st.discarded);
  EXPECT_EQ(output_of(ctx.c, s.drone).replans, 1);
}

TEST(DirectorAsync, DestroyingTheContextWhilePlansRunIsSafe) {
  for (int round = 0; round < 4; ++round) {
    dc_context* c = nullptr;
    ASSERT_EQ(dc_context_create(&c), DC_OK);
    load_studio(c);
    set_synchronous(c, false, 2);
    auto s = two_shot(c);
    const auto v = view_of(s.a, s.b, 0.2 + 0.15 * round);
    ASSERT_EQ(dc_drone_request_framing(c, s.drone, &v), DC_OK);
    ASSERT_EQ(step(c, s.tracked), DC_OK);
    if (round % 2) std::this_thread::sleep_for(std::chrono::milliseconds(round));
    dc_context_destroy(c);  // joins the workers: plans running finish, queued ones are dropped
  }
}

TEST(DirectorAsync, ReplacingTheSceneAndRoadmapWhileAPlanRunsIsSafe) {
  Ctx ctx;
  load_studio(ctx.c);
  auto s = two_shot(ctx.c);
  const auto v = view_of(s.a, s.b);
  ASSERT_EQ(dc_drone_request_framing(ctx.c, s.drone, &v), DC_OK);
  ASSERT_EQ(step(ctx.c, s.tracked), DC_OK);
  // The worker plans on its snapshot: the scene and roadmap it started on stay alive.
  load_studio(ctx.c);
  auto desc = dc_default_obstacle_desc();
  desc.centre = {2, 8, 1.5};
  desc.radius = 0.4;
  dc_obstacle_id ob{};
  ASSERT_EQ(dc_obstacle_add(ctx.c, &desc, &ob), DC_OK) << dc_last_error(ctx.c);
  const auto again = view_of(s.a, s.b, 0.7);
  ASSERT_EQ(dc_drone_request_framing(ctx.c, s.drone, &again), DC_OK);
  // The engine thread moves the obstacle every frame while the worker plans around it.
  for (int k = 0; k < 20; ++k) {
    ASSERT_EQ(dc_obstacle_set_pose(ctx.c, ob, {2 + 0.05 * k, 8, 1.5}, 0, {2.5, 0, 0}), DC_OK);
    ASSERT_EQ(step(ctx.c, s.tracked), DC_OK) << dc_last_error(ctx.c);
    fly(ctx.c, s.tracked);
  }
  settle(ctx.c, s.tracked);
  EXPECT_GE(output_of(ctx.c, s.drone).replans, 1);
  EXPECT_EQ(output_of(ctx.c, s.drone).plan_pending, 0);
}

TEST(DirectorAsync, SynchronousPlanningIsInsideTheStepAndRepeatable) {
  std::vector<dc_vec3> runs[2];
  for (auto& goals : runs) {
    Ctx ctx;
    load_studio(ctx.c);
    set_synchronous(ctx.c, true);
    auto s = two_shot(ctx.c);
    const auto v = view_of(s.a, s.b);
    ASSERT_EQ(dc_drone_request_framing(ctx.c, s.drone, &v), DC_OK);
    for (int k = 0; k < 60; ++k) {
      ASSERT_EQ(step(ctx.c, s.tracked), DC_OK) << dc_last_error(ctx.c);
      const auto& o = output_of(ctx.c, s.drone);
      EXPECT_EQ(o.plan_pending, 0);
      if (k == 0) {
        EXPECT_EQ(o.replanned, 1) << "planned in the requesting step";
      }
      // The actors walk: replans come from inside dc_step too.
      ASSERT_EQ(dc_target_set_pose(ctx.c, s.a, {6 + 0.05 * k, 7, 1.6}, 0, {1.5, 0, 0}), DC_OK);
      ASSERT_EQ(dc_target_set_pose(ctx.c, s.b, {8 + 0.05 * k, 7, 1.6}, 0, {1.5, 0, 0}), DC_OK);
      goals.push_back(o.goal);
      fly(ctx.c, s.tracked);
    }
    EXPECT_GE(output_of(ctx.c, s.drone).replans, 2);
  }
  ASSERT_EQ(runs[0].size(), runs[1].size());
  for (size_t k = 0; k < runs[0].size(); ++k) {
    EXPECT_EQ(runs[0][k].x, runs[1][k].x) << "step " << k;
    EXPECT_EQ(runs[0][k].y, runs[1][k].y) << "step " << k;
    EXPECT_EQ(runs[0][k].z, runs[1][k].z) << "step " << k;
  }
}

// anticipate: anticipation 2 s and view_tolerance 0.3 (the opt-in held-framing configuration).
void expect_continuous_takeups(bool anticipate) {
  Ctx ctx;
  load_studio(ctx.c);
  if (anticipate) {
    auto st = dc_default_director_settings();
    ASSERT_EQ(dc_director_get_settings(ctx.c, &st), DC_OK);
    st.anticipation_horizon = 2;
    ASSERT_EQ(dc_director_set_settings(ctx.c, &st), DC_OK) << dc_last_error(ctx.c);
  }
  auto s = two_shot(ctx.c);
  auto v = view_of(s.a, s.b);
  if (anticipate) v.view_tolerance = 0.3;
  ASSERT_EQ(dc_drone_request_framing(ctx.c, s.drone, &v), DC_OK);
  const auto ds = dc_default_drone_settings();
  dc_vec3 last_goal = s.tracked[0].state.position, last_vel{0, 0, 0};
  int takeups_in_flight = 0;
  double worst_jump = 0, worst_dv = 0, worst_any_jump = 0;
  for (int k = 0; k < 300; ++k) {
    // The actors walk along x and back: the framing goal moves, the director replans.
    const double x = 1.5 * std::sin(k * kDt * 0.8);
    ASSERT_EQ(dc_target_set_pose(ctx.c, s.a, {6 + x, 7, 1.6}, 0, {0, 0, 0}), DC_OK);
    ASSERT_EQ(dc_target_set_pose(ctx.c, s.b, {8 + x, 7, 1.6}, 0, {0, 0, 0}), DC_OK);
    // In lockstep: each replan is taken up one step after it was asked for, in flight.
    ASSERT_EQ(lockstep(ctx.c, s.tracked), DC_OK) << dc_last_error(ctx.c);
    const auto& o = output_of(ctx.c, s.drone);
    const double speed = std::hypot(last_vel.x, last_vel.y, last_vel.z);
    if (o.replanned && o.replans > 1 && speed > 0.1) {
      ++takeups_in_flight;
      worst_jump = std::max(worst_jump, dist(o.goal, last_goal));
      worst_dv = std::max(worst_dv, dist(o.goal_velocity, last_vel));
    }
    if (k > 0 && !(o.safety_flags & (DC_SAFETY_DODGING | DC_SAFETY_ESCAPING))) worst_any_jump = std::max(worst_any_jump, dist(o.goal, last_goal));
    last_goal = o.goal;
    last_vel = o.goal_velocity;
    fly(ctx.c, s.tracked);
  }
  ASSERT_GE(takeups_in_flight, 1) << "the walk made the drone replan in flight";
  // Between take-ups too: a chase past the path's end that stops while the next plan runs
  // does not snap the goal back to the path's end (0.7 m in a frame, with anticipation).
  EXPECT_LE(worst_any_jump, ds.max_speed * kDt * 1.5) << "goal jump in any frame";
  // One frame at full speed: the new curve starts where the drone is, not where it was when
  // the plan was asked for.
  EXPECT_LE(worst_jump, ds.max_speed * kDt * 1.5) << "goal jump when a replan is taken up";
  // The speed change one frame of full acceleration allows, with margin for the turn. With
  // anticipation a replan's path can leave 35 degrees off the flight (a curve at rest starts
  // along its path, and the follower takes up only the speed along it): 0.69 m/s measured,
  // the perpendicular part of the drone's 1.2 m/s. Curves from the drone's motion
  // (plan_from_motion) would remove it; the 1.25 m/s jumps were the chase's (below).
  EXPECT_LE(worst_dv, anticipate ? 0.75 : 0.5) << "goal velocity jump when a replan is taken up";
}

TEST(DirectorAsync, TakingUpAReplanKeepsTheGoalContinuous) { expect_continuous_takeups(false); }

// With anticipation the goal of the walkers swinging along x leads them, so replans reverse or
// turn the path while the drone flies at cruise: the goal jumped 0.25 m at a take-up (the
// horizon re-derived at each replan; now it moves at a bounded rate), and the reference
// velocity jumped 1.25-1.35 m/s at take-ups: the chase past the path's end stopped while the
// plan ran (the viewpoint left the path's end by replan_distance), the reference snapped back
// to the path's end (0.7 m in a frame) and the take-up started from that jump. The stopped
// chase now brakes from its last motion (director_motion.cpp).
TEST(DirectorAsync, TakingUpAReplanWithAnticipationKeepsTheGoalContinuous) { expect_continuous_takeups(true); }

// A master and two coordinated slaves with the actors walking, in lockstep with the workers:
// the slaves' coordination runs on a worker too (its framings arrive in the step after the
// one that asked for it), and two runs give the same goals bit for bit, whatever the load.
// Two slaves in the studio's far corners, beside the two-shot's master.
void add_slaves(dc_context* c, Shot& s, std::vector<dc_drone_id>& slaves) {
  const auto ds = dc_default_drone_settings();
  for (const dc_vec3 p : {dc_vec3{1.5, 1.5, 1.5}, dc_vec3{12.5, 1.5, 1.5}}) {
    dc_drone_id id{};
    const auto st = at(p.x, p.y, p.z);
    ASSERT_EQ(dc_drone_add(c, &ds, &st, &id), DC_OK);
    s.tracked.push_back({id, st, 0});
    slaves.push_back(id);
  }
}

TEST(DirectorAsync, LockstepRunsWithCoordinationRepeatExactly) {
  std::vector<dc_vec3> runs[2];
  for (auto& goals : runs) {
    Ctx ctx;
    load_studio(ctx.c);
    ASSERT_EQ(dc_framing_library_load(ctx.c, DC_SAMPLES_DIR "/framings.json"), DC_OK) << dc_last_error(ctx.c);
    auto s = two_shot(ctx.c);
    std::vector<dc_drone_id> slaves;
    ASSERT_NO_FATAL_FAILURE(add_slaves(ctx.c, s, slaves));
    const auto v = view_of(s.a, s.b);
    ASSERT_EQ(dc_drone_request_framing(ctx.c, s.drone, &v), DC_OK);
    for (int k = 0; k < 120; ++k) {
      ASSERT_EQ(lockstep(ctx.c, s.tracked), DC_OK) << dc_last_error(ctx.c);
      ASSERT_EQ(dc_target_set_pose(ctx.c, s.a, {6 + 0.02 * k, 7, 1.6}, 0, {0.6, 0, 0}), DC_OK);
      ASSERT_EQ(dc_target_set_pose(ctx.c, s.b, {8 + 0.02 * k, 7, 1.6}, 0, {0.6, 0, 0}), DC_OK);
      for (const auto& t : s.tracked) goals.push_back(output_of(ctx.c, t.id).goal);
      fly(ctx.c, s.tracked);
    }
    int framing = 0;
    for (const auto id : slaves) framing += output_of(ctx.c, id).framing >= 0;
    EXPECT_GE(framing, 1) << "the coordinator gave a slave a library framing";
  }
  ASSERT_EQ(runs[0].size(), runs[1].size());
  for (size_t k = 0; k < runs[0].size(); ++k) {
    ASSERT_EQ(runs[0][k].x, runs[1][k].x) << "goal " << k;
    ASSERT_EQ(runs[0][k].y, runs[1][k].y) << "goal " << k;
    ASSERT_EQ(runs[0][k].z, runs[1][k].z) << "goal " << k;
  }
}

// The same layout without waiting: coordinations and plans run on two workers while the
// engine thread keeps stepping (what ThreadSanitizer checks), and the slaves still get their
// framings.
TEST(DirectorAsync, CoordinationOnTheWorkersWhileTheEngineSteps) {
  Ctx ctx;
  load_studio(ctx.c);
  set_synchronous(ctx.c, false, 2);
  ASSERT_EQ(dc_framing_library_load(ctx.c, DC_SAMPLES_DIR "/framings.json"), DC_OK) << dc_last_error(ctx.c);
  auto s = two_shot(ctx.c);
  std::vector<dc_drone_id> slaves;
  ASSERT_NO_FATAL_FAILURE(add_slaves(ctx.c, s, slaves));
  const auto v = view_of(s.a, s.b);
  ASSERT_EQ(dc_drone_request_framing(ctx.c, s.drone, &v), DC_OK);
  for (int k = 0; k < 120; ++k) {
    ASSERT_EQ(dc_target_set_pose(ctx.c, s.a, {6 + 0.02 * k, 7, 1.6}, 0, {0.6, 0, 0}), DC_OK);
    ASSERT_EQ(dc_target_set_pose(ctx.c, s.b, {8 + 0.02 * k, 7, 1.6}, 0, {0.6, 0, 0}), DC_OK);
    ASSERT_EQ(step(ctx.c, s.tracked), DC_OK) << dc_last_error(ctx.c);
    fly(ctx.c, s.tracked);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  settle(ctx.c, s.tracked);
  int framing = 0;
  for (const auto id : slaves) framing += output_of(ctx.c, id).framing >= 0;
  EXPECT_GE(framing, 1) << "the coordinator gave a slave a library framing";
  const auto st = stats(ctx.c);
  EXPECT_EQ(st.requested, st.adopted + st.superseded + st.discarded);
}
