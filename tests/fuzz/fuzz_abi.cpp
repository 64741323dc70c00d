// A C ABI call-sequence driver: the input is a program of up to kMaxOps calls on one context,
// in any order (steps before scenes, requests for removed drones), with values drawn from a
// palette of NaN, infinities, huge, tiny, negative and ordinary numbers, forged ids and wrong
// struct sizes. Invariants after every call: the status is a documented one, a failed call
// leaves a sentence in dc_last_error, results of a successful call are finite, and the
// context still answers (dc_obstacle_count).
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "dronecine/dronecine.h"
#include "harness.hpp"

namespace {

constexpr int kMaxOps = 48;

class Input {
 public:
  Input(const uint8_t* d, size_t n) : d_(d), n_(n) {}
  bool done() const { return at_ >= n_; }
  uint8_t byte() { return at_ < n_ ? d_[at_++] : 0; }
  int32_t small(int32_t n) { return static_cast<int32_t>(byte() % n); }
  double number() {
    static const double palette[] = {0.0, 1.0, -1.0, 0.5, 2.0, 3.0, 0.35, 1e-300, 1e300, -1e300,
                                     std::numeric_limits<double>::quiet_NaN(), INFINITY, -INFINITY, 1e6, 1e7,
                                     -1e7, 1e12, std::numeric_limits<double>::max(), 5.0, 1.5, 0.1, -0.3};
    const uint8_t b = byte();
    if (b < 200) return palette[b % (sizeof palette / sizeof palette[0])];
    double v = 0;  // raw bits
    uint64_t bits = 0;
    for (int i = 0; i < 8; ++i) bits = bits << 8 | byte();
    std::memcpy(&v, &bits, sizeof v);
    return v;
  }
  // Mostly sensible coordinates inside the test room, sometimes anything.
  double coord() { return byte() < 160 ? (byte() % 100) / 10.0 - 2.0 : number(); }
  dc_vec3 vec() { return {coord(), coord(), coord()}; }
  dc_vec2 vec2() { return {number(), number()}; }
  int32_t size_field(int32_t right) { return byte() < 230 ? right : int32(); }
  // Any int32, the edges included (no float-to-int conversion: that would be the harness's UB).
  int32_t int32() {
    static const int32_t palette[] = {0, 1, -1, 2, 3, 7, 8, 9, 100, -100, INT32_MAX, INT32_MIN, 0x7fffffff - 1};
    return palette[byte() % (sizeof palette / sizeof palette[0])];
  }

 private:
  const uint8_t* d_;
  size_t n_, at_ = 0;
};

bool documented(dc_status s) {
  const int32_t v = static_cast<int32_t>(s);
  return v >= DC_OK && v <= DC_ERROR_INTERNAL;
}

struct Driver {
  dc_context* ctx = nullptr;
  Input in;
  std::vector<dc_drone_id> drones;
  std::vector<dc_target_id> targets;
  std::vector<dc_obstacle_id> obstacles;
  bool built = false;

  // Every call goes through here.
  void check(dc_status s, const char* what) {
    FUZZ_CHECK(documented(s), "%s returned undocumented status %d", what, static_cast<int>(s));
    FUZZ_CHECK(s != DC_ERROR_INTERNAL, "%s: internal error: %s", what, dc_last_error(ctx));
    if (s != DC_OK) FUZZ_CHECK(dc_last_error(ctx)[0] != '\0', "%s failed (%s) without a sentence", what, dc_status_name(s));
    dc_last_error(ctx);  // read: the next error is recorded fresh
    int32_t n = -1;
    FUZZ_CHECK(dc_obstacle_count(ctx, &n) == DC_OK || dc_last_error(ctx)[0] != '\0', "context unusable after %s", what);
    dc_last_error(ctx);
  }

  template <typename Id>
  Id pick(const std::vector<Id>& ids) {
    if (!ids.empty() && in.byte() < 200) return ids[static_cast<size_t>(in.small(static_cast<int32_t>(ids.size())))];
    Id forged{};
    forged.index = static_cast<int32_t>(in.byte()) - 8;
    forged.generation = in.byte();
    return forged;
  }

  void load_room() {
    // A 6 x 6 x 3 m room's floor slab and a 1 m pillar; bounds_margin gives the flight volume.
    const double v[] = {0, 0, 0, 6, 0, 0, 6, 6, 0, 0, 6, 0, 2.5, 2.5, 0, 3.5, 2.5, 0, 3.5, 3.5, 0, 2.5, 3.5, 0,
                        2.5, 2.5, 3, 3.5, 2.5, 3, 3.5, 3.5, 3, 2.5, 3.5, 3};
    const int32_t t[] = {0, 1, 2, 0, 2, 3, 4, 5, 9, 4, 9, 8, 5, 6, 10, 5, 10, 9, 6, 7, 11, 6, 11, 10, 7, 4, 8, 7, 8, 11,
                         8, 9, 10, 8, 10, 11};
    dc_scene_settings s = dc_default_scene_settings();
    s.has_ceiling = 1;
    s.ceiling_z = 3;
    s.size = in.size_field(s.size);
    check(dc_scene_load_arrays(ctx, v, 12, t, 12, &s), "dc_scene_load_arrays");
  }

  void op(uint8_t code) {
    switch (code % 17) {
      case 0: load_room(); break;
      case 1: {
        const int32_t n = 3 + in.small(4);
        std::vector<double> v(static_cast<size_t>(3 * n));
        for (double& x : v) x = in.number();
        const int32_t t[] = {0, 1, 2, 0, 2, n - 1};
        dc_scene_settings s = dc_default_scene_settings();
        s.bounds_margin = in.number();
        check(dc_scene_load_arrays(ctx, v.data(), n, t, 2, &s), "dc_scene_load_arrays(fuzzed)");
        break;
      }
      case 2: {
        const dc_vec3 o = in.vec(), d = in.vec();
        dc_ray_hit h{};
        const dc_status s = dc_scene_raycast(ctx, &o, &d, 1, in.number(), &h);
        check(s, "dc_scene_raycast");
        if (s == DC_OK && h.hit) FUZZ_CHECK(std::isfinite(h.distance) && h.distance >= 0, "hit distance %g", h.distance);
        break;
      }
      case 3: {
        int32_t vis = -1;
        const dc_status s = dc_scene_segment_visible(ctx, in.vec(), in.vec(), &vis);
        check(s, "dc_scene_segment_visible");
        if (s == DC_OK) FUZZ_CHECK(vis == 0 || vis == 1, "visible = %d", vis);
        break;
      }
      case 4: {
        double d = -1;
        const dc_status s = dc_scene_clearance(ctx, in.vec(), &d, nullptr);
        check(s, "dc_scene_clearance");
        if (s == DC_OK) FUZZ_CHECK(d >= 0 && !std::isnan(d), "clearance %g", d);
        break;
      }
      case 5: {
        dc_obstacle_desc o = dc_default_obstacle_desc();
        o.size = in.size_field(o.size);
        o.kind = in.small(4);
        o.centre = in.vec();
        o.radius = in.number();
        o.half_extents = in.vec();
        o.half_height = in.number();
        o.yaw = in.number();
        dc_obstacle_id id{};
        const dc_status s = dc_obstacle_add(ctx, &o, &id);
        check(s, "dc_obstacle_add");
        if (s == DC_OK) obstacles.push_back(id);
        break;
      }
      case 6:
        if (in.byte() & 1) check(dc_obstacle_set_pose(ctx, pick(obstacles), in.vec(), in.number(), in.vec()), "dc_obstacle_set_pose");
        else check(dc_obstacle_remove(ctx, pick(obstacles)), "dc_obstacle_remove");
        break;
      case 7: {
        dc_target_id id{};
        const dc_status s = dc_target_add(ctx, in.vec(), in.number(), &id);
        check(s, "dc_target_add");
        if (s == DC_OK) targets.push_back(id);
        break;
      }
      case 8:
        if (in.byte() & 1) check(dc_target_set_pose(ctx, pick(targets), in.vec(), in.number(), in.vec()), "dc_target_set_pose");
        else check(dc_target_remove(ctx, pick(targets)), "dc_target_remove");
        break;
      case 9: {
        dc_drone_settings s = dc_default_drone_settings();
        s.size = in.size_field(s.size);
        if (in.byte() < 64) s.radius = in.number();
        if (in.byte() < 64) s.fov_h = in.number();
        if (in.byte() < 64) s.max_speed = in.number();
        if (in.byte() < 64) s.tilt_min = in.number(), s.tilt_max = in.number();
        s.role = in.byte() < 230 ? in.small(2) : in.int32();
        dc_drone_state st{};
        st.position = in.vec();
        if (in.byte() < 32) st.velocity = in.vec();
        dc_drone_id id{};
        const dc_status r = dc_drone_add(ctx, &s, &st, &id);
        check(r, "dc_drone_add");
        if (r == DC_OK) drones.push_back(id);
        break;
      }
      case 10: {
        dc_view_request v = dc_default_view_request();
        v.size = in.size_field(v.size);
        v.target_count = in.small(4);
        v.targets[0] = pick(targets);
        v.targets[1] = pick(targets);
        if (in.byte() < 64) v.screen[0] = in.vec2();
        if (in.byte() < 64) v.distance = in.number();
        if (in.byte() < 64) v.phi = in.number(), v.theta = in.number();
        check(dc_drone_request_framing(ctx, pick(drones), &v), "dc_drone_request_framing");
        break;
      }
      case 11: {
        const int32_t n = in.small(6);
        std::vector<dc_vec3> pts(static_cast<size_t>(n));
        for (auto& p : pts) p = in.vec();
        check(dc_drone_request_sketch(ctx, pick(drones), pts.data(), n, nullptr), "dc_drone_request_sketch");
        break;
      }
      case 12: {
        std::vector<dc_tracked_drone> tr;
        for (const auto& id : drones)
          if (in.byte() < 128) {
            dc_tracked_drone t{};
            t.id = in.byte() < 240 ? id : pick(drones);
            t.state.position = in.vec();
            t.gimbal_tilt = in.byte() < 200 ? 0 : in.number();
            tr.push_back(t);
          }
        const double dt = in.byte() < 200 ? 1.0 / 30 : in.number();
        check(dc_step(ctx, dt, tr.data(), static_cast<int32_t>(tr.size())), "dc_step");
        const dc_drone_output* out = nullptr;
        int32_t count = 0;
        const dc_status s = dc_step_results(ctx, &out, &count);
        check(s, "dc_step_results");
        if (s == DC_OK)
          for (int32_t i = 0; i < count; ++i) {
            const dc_command& c = out[i].command;
            FUZZ_CHECK(std::isfinite(c.roll) && std::isfinite(c.pitch) && std::isfinite(c.vertical_speed) && std::isfinite(c.yaw_rate),
                       "non-finite command for drone %d", i);
          }
        break;
      }
      case 13: {
        dc_manipulation m = dc_default_manipulation();
        m.size = in.size_field(m.size);
        m.kind = in.small(10);
        m.target_count = in.small(3);
        m.targets[0] = in.vec();
        m.targets[1] = in.vec();
        m.start = {in.vec(), in.number(), in.byte() < 200 ? 0.0 : in.number()};
        m.previous = in.byte() < 128 ? m.start : dc_manipulation_pose{in.vec(), in.number(), in.number()};
        m.value = in.vec2();
        dc_manipulation_result r{};
        r.size = sizeof r;
        check(dc_manipulate(ctx, &m, &r), "dc_manipulate");
        break;
      }
      case 14: {
        if (built) break;  // one build per input keeps each run within the time limit
        built = true;
        dc_roadmap_settings s = dc_default_roadmap_settings();
        s.size = in.size_field(s.size);
        s.coverage_samples = 20 + in.small(40);
        s.max_spheres = 200;
        s.threads = 1;
        if (in.byte() < 32) s.drone_radius = in.number();
        check(dc_roadmap_build(ctx, &s, nullptr, nullptr, nullptr), "dc_roadmap_build");
        break;
      }
      case 15: {
        const int32_t v = in.int32();
        FUZZ_CHECK(dc_status_name(v) != nullptr && dc_plan_status_name(v) != nullptr &&
                       dc_manipulation_kind_name(v) != nullptr,
                   "a name call returned NULL for %d", v);
        break;
      }
      case 16:
        if (in.byte() & 1) check(dc_drone_remove(ctx, pick(drones)), "dc_drone_remove");
        else check(dc_drone_make_master(ctx, pick(drones)), "dc_drone_make_master");
        break;
    }
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  Driver d{nullptr, Input(data, size), {}, {}, {}, false};
  FUZZ_CHECK(dc_context_create(&d.ctx) == DC_OK, "dc_context_create");
  for (int i = 0; i < kMaxOps && !d.in.done(); ++i) d.op(d.in.byte());
  dc_context_destroy(d.ctx);
  return 0;
}
