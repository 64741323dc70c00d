// Bad input through the host CLI, as a new user makes it: one table row per mistake, each
// run through the real dronecine-host binary, asserting its exit code and the key words of
// its message (which must name the key, the drone or the file). Issue 19's findings are rows.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kHost = std::string(DC_BINARY_DIR) + "/host/dronecine-host";
const std::string kSamples = DC_SAMPLES_DIR;

fs::path work_dir() {
  static const fs::path d = [] {
    const fs::path p = fs::temp_directory_path() / ("dc_bad_input_" + std::to_string(::getpid()));
    fs::create_directories(p);
    return p;
  }();
  return d;
}

// A small valid scenario: the studio, two standing actors, one drone framing them.
json base_scenario() {
  json d = json::parse(R"({
    "scene": {"floor_z": 0, "ceiling_z": 4},
    "roadmap": {"coverage_samples": 60},
    "duration": 0.3,
    "targets": [{"name": "A", "waypoints": [{"p": [6, 6.6, 1.7], "t": 0}]},
                {"name": "B", "waypoints": [{"p": [8.2, 6.8, 1.7], "t": 0}]}],
    "drones": [{"name": "cam", "start": [7, 1.2, 1.4]}],
    "timeline": [{"t": 0, "framing": {"targets": ["A", "B"]}}],
    "shots": []
  })");
  d["scene"]["file"] = kSamples + "/scenes/studio.obj";
  d["roadmap"]["cache"] = (work_dir() / "studio.dcrm").string();
  return d;
}

struct Outcome {
  int code;
  std::string output;  // stdout and stderr
};

Outcome run_host(const std::string& args) {
  const fs::path log = work_dir() / "output.txt";
  const std::string cmd = kHost + " " + args + " > " + log.string() + " 2>&1";
  const int status = std::system(cmd.c_str());
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  return {WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), ss.str()};
}

using Edit = std::function<void(json&)>;
Edit set(const std::string& pointer, json value) {
  return [pointer, value](json& d) { d[json::json_pointer(pointer)] = value; };
}
Edit erase(const std::string& pointer) {
  return [pointer](json& d) {
    const json::json_pointer p(pointer);
    d[p.parent_pointer()].erase(p.back());
  };
}

std::string write_file(const std::string& name, const std::string& text) {
  const fs::path p = work_dir() / name;
  std::ofstream(p) << text;
  return p.string();
}

struct Row {
  std::string name;
  std::vector<Edit> edits;        // applied to the base scenario, then `run SCENARIO -o OUT`
  int code;
  std::vector<std::string> words;  // each must appear in the output
  std::string args = {};           // instead of a scenario run: these arguments
};

std::ostream& operator<<(std::ostream& o, const Row& r) { return o << r.name; }

const std::string kExtraBrace =
    "HIERARCHY\nROOT Hips\n{\nOFFSET 0 0 0\n}\n}\nJOINT A\n{\nOFFSET 0 0 0\n}\nMOTION\nFrames: 1\nFrame Time: 0.1\n\n";

const char* const kPlyHead =
    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n";

std::vector<Row> rows() {
  const json obstacle_at_start = json::parse(R"([{"shape": "sphere", "radius": 0.5, "centre": [7, 1.2, 1.4]}])");
  return {
      // Unknown keys and types (issue 15 item 4) name the path and the closest key.
      {"misspelt_fov", {set("/drones/0/fov", 60)}, 1, {"drones[0].fov", "unknown key", "fov_deg"}},
      {"misspelt_theta", {set("/timeline/0/framing/thetaa", 0.5)}, 1, {"timeline[0].framing.thetaa", "theta"}},
      {"misspelt_top_level", {set("/drone", json::array())}, 1, {"unknown key", "drones"}},
      // The safety block (issue 12) is in the same key table.
      {"safety_misspelt", {set("/safety", json::parse(R"({"marign": 0.3})"))}, 1, {"safety.marign", "did you mean \"margin\""}},
      {"safety_margin_range", {set("/safety", json::parse(R"({"margin": 9})"))}, 1, {"safety.margin", "[0, 5]"}},
      {"safety_filter_string", {set("/safety", json::parse(R"({"filter": "on"})"))}, 1, {"safety.filter", "true or false"}},
      {"safety_not_object", {set("/safety", 0.2)}, 1, {"safety", "must be an object"}},
      {"tilt_deg_string", {set("/drones/0/tilt_deg", "x")}, 1, {"drones[0].tilt_deg", "array of 2 numbers"}},
      {"tilt_deg_short", {set("/drones/0/tilt_deg", json::array({-30}))}, 1, {"drones[0].tilt_deg", "2 numbers"}},
      {"tilt_deg_inverted", {set("/drones/0/tilt_deg", json::array({10, -30}))}, 1, {"drones[0].tilt_deg", "min <= max"}},
      {"short_screen", {set("/timeline/0/framing/screen", json::parse("[[0.3, 0]]"))}, 1, {"screen", "1 positions for 2 targets"}},
      {"screen_off_image", {set("/timeline/0/framing/screen", json::parse("[[2, 0], [0, 0]]"))}, 1, {"screen[0][0]", "[-1, 1]"}},
      {"drone_without_start", {erase("/drones/0/start")}, 1, {"drones[0]", "missing required key", "start"}},
      {"duration_string", {set("/duration", "10")}, 1, {"duration", "must be a number"}},
      {"duration_huge", {set("/duration", 1e9)}, 1, {"duration", "3600"}},
      {"dt_zero", {set("/dt", 0)}, 1, {"dt", "(0, 0.2]"}},
      {"seed_fraction", {set("/seed", 1.5)}, 1, {"seed", "integer"}},
      {"scene_missing", {erase("/scene")}, 1, {"scene"}},
      {"scene_file_number", {set("/scene/file", 3)}, 1, {"scene.file", "string"}},
      {"scene_up_axis", {set("/scene/up_axis", "x")}, 1, {"scene.up_axis", "y|z"}},
      {"scene_scale_negative", {set("/scene/scale", -1)}, 1, {"scene.scale"}},
      {"scene_file_missing", {set("/scene/file", "/nonexistent/none.obj")}, 1, {"none.obj"}},
      {"roadmap_radius_zero", {set("/roadmap/drone_radius", 0)}, 1, {"roadmap.drone_radius"}},
      {"roadmap_cache_directory", {set("/roadmap/cache", work_dir().string())}, 1, {"is a directory"}},
      {"target_both_tracks", {set("/targets/0/bvh", "x.bvh")}, 1, {"targets[0]", "exactly one of"}},
      {"target_no_track", {erase("/targets/0/waypoints")}, 1, {"targets[0]", "exactly one of"}},
      {"waypoint_2d", {set("/targets/0/waypoints/0/p", json::array({1, 2}))}, 1, {"targets[0].waypoints[0].p", "3 numbers"}},
      {"target_duplicate", {set("/targets/1/name", "A")}, 1, {"targets[1].name", "duplicate"}},
      {"target_loop_string", {set("/targets/0/loop", "yes")}, 1, {"targets[0].loop", "true or false"}},
      {"bvh_extra_brace", {set("/targets/0", json{{"name", "A"}, {"bvh", write_file("extra_brace.bvh", kExtraBrace)}})}, 1,
       {"target 'A'", "'}'"}},
      {"bvh_missing", {set("/targets/0", json{{"name", "A"}, {"bvh", "/nonexistent.bvh"}})}, 1, {"target 'A'", "nonexistent.bvh"}},
      // Silent acceptances of issue 19, now refused.
      {"role_boss", {set("/drones/0/role", "boss")}, 1, {"drones[0].role", "master|slave", "boss"}},
      {"all_slaves", {set("/drones/0/role", "slave")}, 1, {"exactly one", "master", "found 0"}},
      {"two_masters", {set("/drones/1", json{{"name", "cam2"}, {"start", {7, 2.5, 1.4}}})}, 1, {"exactly one", "found 2"}},
      {"duplicate_drones", {set("/drones/1", json{{"name", "cam"}, {"role", "slave"}, {"start", {7, 2.5, 1.4}}})}, 1,
       {"drones[1].name", "duplicate"}},
      {"radius_100", {set("/drones/0/radius", 100)}, 1, {"drones[0].radius", "[0.05, 2]"}},
      {"wind_1e6", {set("/wind_gusts", 1e6)}, 1, {"wind_gusts", "[0, 10]"}},
      {"fov_180", {set("/drones/0/fov_deg", 180)}, 1, {"drones[0].fov_deg"}},
      {"max_speed_negative", {set("/drones/0/max_speed", -1)}, 1, {"drones[0].max_speed"}},
      {"start_outside_scene", {set("/drones/0/start", json::array({100, 1, 1}))}, 1, {"drone 'cam'", "outside the scene bounds"}},
      {"start_1e300", {set("/drones/0/start", json::array({1e300, 0, 1}))}, 1, {"drones[0].start[0]"}},
      {"start_in_wall", {set("/drones/0/start", json::array({-0.1, 5, 1.4}))}, 1, {"drone 'cam'", "static geometry"}},
      {"start_in_obstacle", {set("/obstacles", obstacle_at_start)}, 1, {"drone 'cam'", "inside obstacle 0"}},
      {"no_drones", {set("/drones", json::array())}, 1, {"drones", "at least one drone"}},
      // Output names stay inside -o.
      {"shot_escapes", {set("/shots", json::parse(R"([{"t": 0.1, "name": "../../escaped"}])"))}, 1, {"shots[0].name", "../../escaped"}},
      {"drone_name_escapes", {set("/drones/0/name", "../x")}, 1, {"drones[0].name"}},
      {"shot_time_string", {set("/shots", json::parse(R"([{"t": "x"}])"))}, 1, {"shots[0].t", "number"}},
      {"shot_width_zero", {set("/shot_width", 0)}, 1, {"shot_width"}},
      // One unit convention: obstacle yaw is yaw_deg now.
      {"obstacle_yaw_radians", {set("/obstacles", json::parse(R"([{"centre": [3, 9, 1], "yaw": 0.5}])"))}, 1,
       {"obstacles[0].yaw", "yaw_deg"}},
      {"obstacle_kind_old", {set("/obstacles", json::parse(R"([{"centre": [3, 9, 1], "kind": "box"}])"))}, 1,
       {"obstacles[0].kind", "shape"}},
      {"obstacle_shape_cube", {set("/obstacles", json::parse(R"([{"centre": [3, 9, 1], "shape": "cube"}])"))}, 1,
       {"obstacles[0].shape", "sphere|box|capsule"}},
      {"obstacle_both_paths", {set("/obstacles", json::parse(R"([{"centre": [3, 9, 1], "waypoints": [{"p": [3, 9, 1]}]}])"))}, 1,
       {"obstacles[0]", "exactly one of"}},
      // Timeline references.
      {"unknown_target", {set("/timeline/0/framing/targets", json::array({"A", "C"}))}, 1, {"unknown target \"C\""}},
      {"no_targets", {set("/timeline/0/framing/targets", json::array())}, 1, {"framing.targets", "1 to 2"}},
      {"unknown_drone", {set("/timeline/0/drone", "nobody")}, 1, {"timeline[0].drone", "unknown drone"}},
      {"empty_entry", {set("/timeline", json::parse(R"([{"t": 0}])"))}, 1, {"timeline[0]", "exactly one of"}},
      {"negative_time", {set("/timeline/0/t", -1)}, 1, {"timeline[0].t"}},
      {"hold_false", {set("/timeline", json::parse(R"([{"t": 0, "hold": false}])"))}, 1, {"timeline[0].hold"}},
      {"sketch_point_far", {set("/timeline", json::parse(R"([{"t": 0, "sketch": {"points": [[1, 1, 1], [1e12, 1, 1]]}}])"))}, 1,
       {"sketch.points[1][0]"}},
      {"framing_library_missing", {set("/framings", "/nonexistent/framings.json")}, 1, {"framings.json"}},
      // The command line.
      {"valid_run", {}, 0, {"wrote"}},
      {"no_scenario_file", {}, 1, {"cannot open scenario"}, "run /nonexistent.json"},
      {"not_json", {}, 1, {"not valid JSON"}, "run " + write_file("not.json", "{\"scene\": ")},
      {"unknown_option", {}, 2, {"--frobnicate"}, "run x.json --frobnicate"},
      {"fly_negative_count", {}, 2, {"--count"}, "fly x.json --emulate --count -3"},
      {"inspect_huge_obj", {}, 1, {"farther than"},
       "inspect " + write_file("huge.obj", "v 0 0 0\nv 1e30 0 0\nv 0 1 1e20\nf 1 2 3\n")},
      // assimp aborts (a face without indices trips an ai_assert in its triangulation) or
      // crashes (a truncated binary PLY) inside the import: the host survives and says so.
      {"inspect_ply_empty_face", {}, 1, {"crashed the importer", "signal 6"},
       "inspect " + write_file("empty_face.ply", std::string(kPlyHead) + "element face 1\nproperty list uchar int vertex_indices\n"
                                                  "end_header\n0 0 0\n1 0 0\n0 1 0\n0\n")},
      {"inspect_ply_truncated_binary", {}, 1, {"crashed the importer"},
       "inspect " + write_file("truncated.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
                                                 "property float y\nproperty float z\nelement face 1\n"
                                                 "property list uchar int vertex_indices\nend_header\n" + std::string(2, '\0'))},
      {"help_shows_defaults_and_exit_codes", {}, 0, {"Exit codes", "TEXT=out"}, "run --help"},
  };
}

class HostBadInput : public ::testing::TestWithParam<Row> {};

TEST_P(HostBadInput, ExitCodeAndMessage) {
  const Row& r = GetParam();
  std::string args = r.args;
  if (args.empty()) {
    json d = base_scenario();
    for (const auto& e : r.edits) e(d);
    const std::string file = write_file(r.name + ".json", d.dump(1));
    args = "run " + file + " -o " + (work_dir() / ("out_" + r.name)).string() + " --quiet";
  }
  const Outcome o = run_host(args);
  EXPECT_EQ(o.code, r.code) << args << "\n" << o.output;
  for (const auto& w : r.words) EXPECT_NE(o.output.find(w), std::string::npos) << "missing '" << w << "' in:\n" << o.output;
  if (r.code != 0) {
    EXPECT_EQ(o.output.find("unexpected error"), std::string::npos) << o.output;
  }
}

INSTANTIATE_TEST_SUITE_P(Table, HostBadInput, ::testing::ValuesIn(rows()),
                         [](const auto& info) { return info.param.name; });

TEST(HostBadInput, TableHasTheRowsTheIssueAsks) { EXPECT_GE(rows().size(), 60u); }

// A shot named to escape the output folder writes nothing outside it.
TEST(HostBadInput, EscapingShotWritesNothingOutside) {
  json d = base_scenario();
  d["shots"] = json::parse(R"([{"t": 0.1, "name": "../../escaped"}])");
  const fs::path out = work_dir() / "deep" / "a" / "out";
  run_host("run " + write_file("escape.json", d.dump()) + " -o " + out.string() + " --quiet");
  for (const auto& e : fs::recursive_directory_iterator(work_dir()))
    EXPECT_EQ(e.path().filename().string().find("escaped"), std::string::npos) << e.path();
}

}  // namespace
