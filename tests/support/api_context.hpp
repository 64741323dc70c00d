#pragma once
// One dc_context per test, destroyed at scope exit, with the scenes the C ABI suites use.
#include <gtest/gtest.h>

#include <string>

#include "box_mesh.hpp"
#include "dronecine/dronecine.h"

namespace dctest {

struct Ctx {
  dc_context* c = nullptr;
  Ctx() { EXPECT_EQ(dc_context_create(&c), DC_OK); }
  ~Ctx() { dc_context_destroy(c); }
  Ctx(const Ctx&) = delete;
  Ctx& operator=(const Ctx&) = delete;
  std::string error() { return dc_last_error(c); }
  // floor_and_cube() under a 3 m ceiling.
  void load_cube() {
    auto s = floor_and_cube();
    dc_scene_settings st = dc_default_scene_settings();
    st.has_ceiling = 1;
    st.ceiling_z = 3;
    ASSERT_EQ(dc_scene_load_arrays(c, s.xyz.data(), s.vertex_count(), s.indices.data(), s.triangle_count(), &st), DC_OK)
        << error();
  }
  // A 20 x 20 m room with a 5 m ceiling, plus `extra` geometry.
  void load_room(Soup extra = {}) {
    extra.box(0, 0, -0.1, 20, 20, 0);
    dc_scene_settings s = dc_default_scene_settings();
    s.has_ceiling = 1;
    s.ceiling_z = 5.0;
    ASSERT_EQ(dc_scene_load_arrays(c, extra.xyz.data(), extra.vertex_count(), extra.indices.data(),
                                   extra.triangle_count(), &s),
              DC_OK)
        << error();
  }
};

}  // namespace dctest
