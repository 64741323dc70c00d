// The roadmap and planning C ABI, used as an engine would: only dronecine.h.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "api_context.hpp"
#include "dronecine/dronecine.h"

namespace {

using dctest::Ctx;

void load_studio(dc_context* c) {
  auto s = dc_default_scene_settings();
  s.has_floor = 1;
  s.floor_z = 0;
  ASSERT_EQ(dc_scene_load_file(c, DC_SAMPLES_DIR "/scenes/studio.obj", &s), DC_OK) << dc_last_error(c);
}

dc_roadmap_settings quick() {
  auto s = dc_default_roadmap_settings();
  s.visibility_rays = 4;
  return s;
}

int32_t count_calls(double, const char*, void* user) {
  ++*static_cast<int*>(user);
  return 0;
}
int32_t cancel_at_graph(double, const char* phase, void*) { return std::string(phase) == "graph" ? 1 : 0; }


}  // namespace

namespace {
dc_roadmap_stats stats(dc_context* c) {
  dc_roadmap_stats s{};
  s.size = sizeof s;
  EXPECT_EQ(dc_roadmap_get_stats(c, &s), DC_OK) << dc_last_error(c);
  return s;
}
dc_plan_result empty_result() {
  dc_plan_result r{};
  r.size = sizeof r;
  return r;
}
}  // namespace

TEST(RoadmapApi, NeedsASceneAndSettingsFromTheDefaultFunction) {
  Ctx ctx;
  auto s = quick();
  EXPECT_EQ(dc_roadmap_build(ctx.c, &s, nullptr, nullptr, nullptr), DC_ERROR_NO_SCENE);
  dc_last_error(ctx.c);
  load_studio(ctx.c);
  dc_roadmap_settings raw{};
  EXPECT_EQ(dc_roadmap_build(ctx.c, &raw, nullptr, nullptr, nullptr), DC_ERROR_BAD_SETTINGS);
  dc_last_error(ctx.c);
  s.drone_radius = NAN;
  EXPECT_EQ(dc_roadmap_build(ctx.c, &s, nullptr, nullptr, nullptr), DC_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(dc_last_error(ctx.c)).find("drone_radius"), std::string::npos);
  dc_roadmap_stats st{};
  st.size = sizeof st;
  EXPECT_EQ(dc_roadmap_get_stats(ctx.c, &st), DC_ERROR_NOT_READY);
}

TEST(RoadmapApi, BuildReportsProgressAndCancelKeepsThePreviousRoadmap) {
  Ctx ctx;
  load_studio(ctx.c);
  auto s = quick();
  int calls = 0;
  ASSERT_EQ(dc_roadmap_build(ctx.c, &s, nullptr, count_calls, &calls), DC_OK) << dc_last_error(ctx.c);
  EXPECT_GT(calls, 1);
  const auto before = stats(ctx.c);
  EXPECT_GT(before.sphere_count, 10);
  EXPECT_GT(before.node_count, before.sphere_count / 2);
  s.seed = 77;
  EXPECT_EQ(dc_roadmap_build(ctx.c, &s, nullptr, cancel_at_graph, nullptr), DC_ERROR_CANCELLED);
  EXPECT_NE(std::string(dc_last_error(ctx.c)).find("cancelled"), std::string::npos);
  const auto after = stats(ctx.c);
  EXPECT_EQ(after.sphere_count, before.sphere_count);
  EXPECT_EQ(after.node_count, before.node_count);
}

TEST(RoadmapApi, CacheRoundTripAndCorruptionThroughTheAbi) {
  Ctx ctx;
  load_studio(ctx.c);
  const std::string path = std::string(DC_BINARY_DIR) + "/roadmap_api_test.dcrm";
  std::remove(path.c_str());
  auto s = quick();
  ASSERT_EQ(dc_roadmap_build(ctx.c, &s, path.c_str(), nullptr, nullptr), DC_OK) << dc_last_error(ctx.c);
  EXPECT_EQ(stats(ctx.c).cache_outcome, DC_CACHE_BUILT_SAVED);
  const auto first = stats(ctx.c);
  ASSERT_EQ(dc_roadmap_build(ctx.c, &s, path.c_str(), nullptr, nullptr), DC_OK);
  EXPECT_EQ(stats(ctx.c).cache_outcome, DC_CACHE_LOADED);
  EXPECT_EQ(stats(ctx.c).node_count, first.node_count);
  FILE* f = std::fopen(path.c_str(), "r+b");
  ASSERT_NE(f, nullptr);
  std::fseek(f, 100, SEEK_SET);
  std::fputc(0x42, f);
  std::fclose(f);
  ASSERT_EQ(dc_roadmap_build(ctx.c, &s, path.c_str(), nullptr, nullptr), DC_OK);
  EXPECT_EQ(stats(ctx.c).cache_outcome, DC_CACHE_REBUILT);
  const char* msg = nullptr;
  ASSERT_EQ(dc_roadmap_cache_message(ctx.c, &msg), DC_OK);
  EXPECT_NE(std::string(msg).find("corrupt"), std::string::npos) << msg;
  std::remove(path.c_str());
}

TEST(RoadmapApi, ArraysHonourCapacity) {
  Ctx ctx;
  load_studio(ctx.c);
  auto s = quick();
  ASSERT_EQ(dc_roadmap_build(ctx.c, &s, nullptr, nullptr, nullptr), DC_OK);
  int32_t n = 0;
  ASSERT_EQ(dc_roadmap_get_nodes(ctx.c, nullptr, 0, &n), DC_ERROR_CAPACITY);
  dc_last_error(ctx.c);
  EXPECT_EQ(n, stats(ctx.c).node_count);
  std::vector<dc_portal> nodes(n);
  ASSERT_EQ(dc_roadmap_get_nodes(ctx.c, nodes.data(), n, &n), DC_OK);
  for (const auto& p : nodes) EXPECT_GT(p.radius, 0);
  int32_t ns = 0;
  dc_roadmap_get_spheres(ctx.c, nullptr, 0, &ns);
  dc_last_error(ctx.c);
  std::vector<dc_sphere> spheres(ns);
  ASSERT_EQ(dc_roadmap_get_spheres(ctx.c, spheres.data(), ns, &ns), DC_OK);
  int32_t ne = 0;
  dc_roadmap_get_edges(ctx.c, nullptr, 0, &ne);
  dc_last_error(ctx.c);
  EXPECT_EQ(ne, stats(ctx.c).edge_count);
  double v = -1;
  EXPECT_EQ(dc_roadmap_sphere_visibility(ctx.c, 0, 0, &v), DC_OK);
  EXPECT_EQ(v, 1.0);
  EXPECT_EQ(dc_roadmap_sphere_visibility(ctx.c, 0, ns, &v), DC_ERROR_INVALID_ARGUMENT);
}

TEST(RoadmapApi, FramingAndSketchPlansAndInvalidation) {
  Ctx ctx;
  load_studio(ctx.c);
  auto s = quick();
  ASSERT_EQ(dc_roadmap_build(ctx.c, &s, nullptr, nullptr, nullptr), DC_OK);
  int32_t ns = 0;
  dc_roadmap_get_spheres(ctx.c, nullptr, 0, &ns);
  dc_last_error(ctx.c);
  std::vector<dc_sphere> spheres(ns);
  dc_roadmap_get_spheres(ctx.c, spheres.data(), ns, &ns);
  // Start and goal at two sphere centres far apart: both are safe drone centres.
  size_t a = 0, b = 0;
  double best = 0;
  for (size_t i = 0; i < spheres.size(); i += 3)
    for (size_t j = 0; j < spheres.size(); j += 3) {
      const double d = std::hypot(spheres[i].centre.x - spheres[j].centre.x, spheres[i].centre.y - spheres[j].centre.y);
      if (d > best) best = d, a = i, b = j;
    }
  auto req = dc_default_framing_plan_request();
  req.start = spheres[a].centre;
  req.goal = spheres[b].centre;
  req.target_a = {6, 5, 1.6};
  req.target_b = {8, 6, 1.6};
  for (int32_t metric : {DC_METRIC_TAU, DC_METRIC_EUCLIDEAN}) {
    req.metric = metric;
    auto res = empty_result();
    ASSERT_EQ(dc_plan_framing(ctx.c, &req, &res), DC_OK) << dc_last_error(ctx.c);
    ASSERT_EQ(res.status, DC_PLAN_EXACT) << dc_plan_status_name(res.status);
    ASSERT_GE(res.point_count, 2);
    EXPECT_EQ(res.nodes[0], -1);
    EXPECT_EQ(res.nodes[res.point_count - 1], -2);
    EXPECT_EQ(res.sketch_index, nullptr);
    for (int32_t i = 1; i + 1 < res.point_count; ++i) EXPECT_GT(res.portals[i].radius, 0);
  }
  int32_t valid = 0, bad = -1;
  ASSERT_EQ(dc_plan_check(ctx.c, DC_PATH_FRAMING, &valid, &bad), DC_OK);
  EXPECT_EQ(valid, 1);
  // Drop an obstacle on the last plan's middle point.
  auto res = empty_result();
  ASSERT_EQ(dc_plan_framing(ctx.c, &req, &res), DC_OK);
  auto d = dc_default_obstacle_desc();
  d.centre = res.points[res.point_count / 2];
  d.radius = 0.3;
  dc_obstacle_id id{};
  ASSERT_EQ(dc_obstacle_add(ctx.c, &d, &id), DC_OK);
  ASSERT_EQ(dc_plan_check(ctx.c, DC_PATH_FRAMING, &valid, &bad), DC_OK);
  EXPECT_EQ(valid, 0);
  EXPECT_GE(bad, 0);
  ASSERT_EQ(dc_plan_framing(ctx.c, &req, &res), DC_OK);
  if (res.status == DC_PLAN_EXACT) {
    ASSERT_EQ(dc_plan_check(ctx.c, DC_PATH_FRAMING, &valid, &bad), DC_OK);
    EXPECT_EQ(valid, 1);
  }
  // A sketch along the same straight line.
  const dc_vec3 sketch[3] = {spheres[a].centre,
                             {(spheres[a].centre.x + spheres[b].centre.x) / 2, (spheres[a].centre.y + spheres[b].centre.y) / 2, 1.5},
                             spheres[b].centre};
  auto sreq = dc_default_sketch_plan_request();
  auto sres = empty_result();
  ASSERT_EQ(dc_plan_sketch(ctx.c, sketch, 3, &sreq, &sres), DC_OK) << dc_last_error(ctx.c);
  ASSERT_TRUE(sres.status == DC_PLAN_EXACT || sres.status == DC_PLAN_APPROXIMATE) << dc_plan_status_name(sres.status);
  ASSERT_NE(sres.sketch_index, nullptr);
  for (int32_t i = 1; i < sres.point_count; ++i) EXPECT_GT(sres.sketch_index[i], sres.sketch_index[i - 1]);
  EXPECT_EQ(dc_plan_sketch(ctx.c, sketch, 1, &sreq, &sres), DC_ERROR_INVALID_ARGUMENT);
  dc_last_error(ctx.c);
  // Start inside the obstacle.
  req.start = d.centre;
  ASSERT_EQ(dc_plan_framing(ctx.c, &req, &res), DC_OK);
  EXPECT_EQ(res.status, DC_PLAN_INVALID_START);
  EXPECT_EQ(dc_plan_check(ctx.c, DC_PATH_FRAMING, &valid, &bad), DC_ERROR_NOT_READY);
}

TEST(RoadmapApi, RegionsTagNodesAndReloadingTheSceneInvalidatesTheRoadmap) {
  Ctx ctx;
  load_studio(ctx.c);
  auto s = quick();
  ASSERT_EQ(dc_roadmap_build(ctx.c, &s, nullptr, nullptr, nullptr), DC_OK);
  // Half-space x <= 3 as one region: every node there is blocked.
  const dc_plane plane{{2, 0, 0}, 6};
  const int32_t counts[1] = {1};
  ASSERT_EQ(dc_roadmap_set_regions(ctx.c, &plane, counts, 1), DC_OK) << dc_last_error(ctx.c);
  EXPECT_GT(stats(ctx.c).blocked_nodes, 0);
  const dc_plane zero{{0, 0, 0}, 1};
  EXPECT_EQ(dc_roadmap_set_regions(ctx.c, &zero, counts, 1), DC_ERROR_INVALID_ARGUMENT);
  dc_last_error(ctx.c);
  ASSERT_EQ(dc_roadmap_set_regions(ctx.c, nullptr, nullptr, 0), DC_OK);
  EXPECT_EQ(stats(ctx.c).blocked_nodes, 0);
  auto ss = dc_default_scene_settings();
  ASSERT_EQ(dc_scene_load_file(ctx.c, DC_SAMPLES_DIR "/scenes/bench_low_18x18x4.obj", &ss), DC_OK);
  dc_roadmap_stats st{};
  st.size = sizeof st;
  EXPECT_EQ(dc_roadmap_get_stats(ctx.c, &st), DC_ERROR_NOT_READY);
  EXPECT_NE(std::string(dc_last_error(ctx.c)).find("another scene"), std::string::npos);
}
