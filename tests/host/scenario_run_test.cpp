// Whole scenario runs through the public C ABI, as the host flies them: tracking precision,
// determinism, replanning around an obstacle that moves onto the path, and multi-drone runs
// with no hard conflict at any frame (no slave in the master's shot, no two drones touching),
// each checked here independently of the planner and coordinator.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "run_loop.hpp"

using namespace host;

namespace {

namespace fs = std::filesystem;

// A scenario from samples/, with its roadmap cache moved to a private folder so parallel
// tests never share a cache file.
Scenario sample(const std::string& name, const std::string& tag) {
  Scenario sc = load_scenario(std::string(DC_SAMPLES_DIR) + "/scenarios/" + name);
  const fs::path dir = fs::temp_directory_path() / ("dronecine_test_" + tag);
  fs::create_directories(dir);
  sc.doc["roadmap"]["cache"] = (dir / "roadmap.dcrm").string();
  return sc;
}

void run_to_end(ScenarioRun& run) {
  while (!run.finished()) run.tick();
}

struct Track {
  double mean = 0, max = 0;
};
Track tracking(const RunDrone& d) {
  Track t;
  int n = 0;
  for (const auto& s : d.samples)
    if (s.tracking_error >= 0) {
      t.mean += s.tracking_error;
      t.max = std::max(t.max, s.tracking_error);
      ++n;
    }
  if (n) t.mean /= n;
  return t;
}

// Is p inside the view frustum of a camera at eye with yaw and tilt (no roll), horizontal
// FOV fov and aspect? Written from the conventions, not with the plugin's frustum code.
bool in_view(const dc_vec3& eye, double yaw, double tilt, double fov, double aspect, const dc_vec3& p) {
  const double cy = std::cos(yaw), sy = std::sin(yaw), ct = std::cos(tilt), st = std::sin(tilt);
  const double fx = -sy * ct, fy = cy * ct, fz = st;  // forward
  const double rx = cy, ry = sy;                        // right (horizontal)
  const double ux = -sy * -st * 0 + (ry * fz), uy = -(rx * fz), uz = rx * fy - ry * fx;  // right x forward
  const double vx = p.x - eye.x, vy = p.y - eye.y, vz = p.z - eye.z;
  const double depth = vx * fx + vy * fy + vz * fz;
  if (depth <= 0.05) return false;
  const double th = std::tan(fov / 2);
  const double x = (vx * rx + vy * ry) / depth / th;
  const double y = (vx * ux + vy * uy + vz * uz) / depth / (th / aspect);
  return std::abs(x) <= 1 && std::abs(y) <= 1;
}

double dist(const dc_vec3& a, const dc_vec3& b) { return std::hypot(a.x - b.x, a.y - b.y, a.z - b.z); }

}  // namespace

TEST(ScenarioRun, DefaultScenarioFollowsWithinThePapersPrecisionAndIsDeterministic) {
  const Scenario sc = sample("default.json", "default");
  Context ctx1, ctx2;
  ScenarioRun a(ctx1, sc, true), b(ctx2, sc, true);
  run_to_end(a);
  run_to_end(b);
  EXPECT_EQ(a.trajectory_hash(), b.trajectory_hash()) << "same scenario and seed, same trajectory";
  const RunDrone& d = a.drones().front();
  const Track t = tracking(d);
  EXPECT_LT(t.mean, 0.1) << "mean distance to the trajectory";
  EXPECT_LT(t.max, 0.4) << "the paper's real drone stayed under 0.4 m";
  int framed = 0, visible = 0, replans = 0;
  for (const auto& s : d.samples) {
    EXPECT_GT(s.clearance, d.settings.radius - 0.05) << "t=" << s.t;
    if (s.framed) {
      ++framed;
      visible += s.targets_visible == s.out.framed_count;
    }
    replans += s.out.replanned;
  }
  EXPECT_GT(framed, static_cast<int>(d.samples.size() * 0.9));
  EXPECT_GT(visible, framed * 0.95) << "both actors on screen and unoccluded";
  EXPECT_GE(replans, 3) << "three requests, and the actors walk";
}

TEST(ScenarioRun, ReplansAroundAnObstacleThatMovesOntoThePath) {
  Scenario sc = sample("default.json", "obstacle");
  auto& doc = sc.doc;
  doc["duration"] = 16.0;
  doc["targets"] = nlohmann::json::parse(R"([
    {"name": "A", "waypoints": [{"p": [6.0, 10.0, 1.6], "t": 0}]},
    {"name": "B", "waypoints": [{"p": [8.0, 10.0, 1.6], "t": 0}]}])");
  doc["drones"][0]["start"] = {7.0, 1.0, 1.6};
  // The viewpoint is straight ahead (+Y); from 0.5 s a 0.7 m ball rolls onto the line
  // between and stops there at 2.5 s, ahead of the drone.
  doc["obstacles"] = nlohmann::json::parse(R"([{"shape": "sphere", "radius": 0.7, "waypoints": [
    {"p": [2.0, 4.5, 1.6], "t": 0}, {"p": [2.0, 4.5, 1.6], "t": 0.5}, {"p": [7.0, 4.5, 1.6], "t": 2.5}]}])");
  doc["timeline"] = nlohmann::json::parse(R"([{"t": 0, "drone": "master",
    "framing": {"targets": ["A", "B"], "phi": 0.1, "theta": 0.5}}])");
  doc["shots"] = nlohmann::json::array();
  Context ctx;
  ScenarioRun run(ctx, sc, true);
  int replans_after = 0;
  double closest = INFINITY;
  while (!run.finished()) {
    run.tick();
    const Sample& s = run.drones().front().samples.back();
    if (s.t > 0.5) replans_after += s.out.replanned;
    const double t = std::min(s.t, 2.5);
    const double bx = t <= 0.5 ? 2.0 : 2.0 + 5.0 * (t - 0.5) / 2.0;
    closest = std::min(closest, dist(s.state.position, {bx, 4.5, 1.6}) - 0.7);
  }
  EXPECT_GE(replans_after, 1) << "the path through the ball's new place is replanned";
  EXPECT_GT(closest, 0.25) << "the drone never touches the ball";
  const Sample& last = run.drones().front().samples.back();
  EXPECT_LT(dist(last.state.position, last.out.viewpoint), 0.5) << "and still reaches the shot";
}

class MultiDrone : public ::testing::TestWithParam<const char*> {};

TEST_P(MultiDrone, NoHardConflictAtAnyFrame) {
  const Scenario sc = sample(GetParam(), std::string("multi_") + GetParam());
  Context ctx;
  ScenarioRun run(ctx, sc, true);
  int checked = 0, in_shot = 0, too_close = 0;
  double min_pair = INFINITY;
  while (!run.finished()) {
    run.tick();
    auto& drones = run.drones();
    // Pairwise distance is a hard constraint at every tick, transit included.
    for (size_t i = 0; i < drones.size(); ++i)
      for (size_t j = i + 1; j < drones.size(); ++j) {
        const double dd = dist(drones[i].samples.back().state.position, drones[j].samples.back().state.position);
        min_pair = std::min(min_pair, dd);
        too_close += dd < drones[i].settings.radius + drones[j].settings.radius;
      }
    int master = -1;
    for (size_t i = 0; i < drones.size(); ++i)
      if (drones[i].samples.back().out.role == DC_ROLE_MASTER) master = static_cast<int>(i);
    ASSERT_GE(master, 0);
    const Sample& m = drones[master].samples.back();
    for (size_t i = 0; i < drones.size(); ++i) {
      if (static_cast<int>(i) == master) continue;
      ++checked;
      in_shot += in_view(m.state.position, m.state.yaw, m.gimbal_tilt, drones[master].settings.fov_h,
                         drones[master].settings.aspect, drones[i].samples.back().state.position);
    }
  }
  EXPECT_GT(checked, 0);
  EXPECT_EQ(too_close, 0) << "closest pair " << min_pair << " m";
  EXPECT_EQ(in_shot, 0) << "slave seen by the master in " << in_shot << " of " << checked << " checks";
}
INSTANTIATE_TEST_SUITE_P(Scenarios, MultiDrone, ::testing::Values("two_drones.json", "three_drones.json", "four_drones.json"));
