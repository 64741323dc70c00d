// dronecine-host inspect SCENE: bounds, triangles, free volume.
#include <cstdio>

#include "command.hpp"

namespace host {
namespace {

const Register reg{{"inspect", "Load a scene and print its bounds, triangle count and free volume",
                    [](CLI::App& app) {
                      auto path = std::make_shared<std::string>();
                      auto up = std::make_shared<int>(-1);
                      app.add_option("scene", *path, "scene file (glTF, OBJ, FBX, ...)")->required();
                      app.add_option("--up", *up, "asset up axis: 0 = Z, 1 = Y (default: from extension)");
                      return [path, up] {
                        Context ctx;
                        load_scene(ctx, *path, *up);
                        dc_scene_info info{};
                        info.size = sizeof info;
                        ctx.check(dc_scene_get_info(ctx.get(), &info), "dc_scene_get_info");
                        std::printf("scene        %s\n", path->c_str());
                        std::printf("triangles    %d (%d degenerate dropped), vertices %d\n", info.triangle_count,
                                    info.dropped_degenerate, info.vertex_count);
                        std::printf("bounds       [%.2f, %.2f] x [%.2f, %.2f] x [%.2f, %.2f] m\n", info.bounds_min.x,
                                    info.bounds_max.x, info.bounds_min.y, info.bounds_max.y, info.bounds_min.z,
                                    info.bounds_max.z);
                        std::printf("floor/ceil   %.2f / %.2f m\n", info.floor_z, info.ceiling_z);
                        const double vol = (info.bounds_max.x - info.bounds_min.x) *
                                           (info.bounds_max.y - info.bounds_min.y) *
                                           (info.bounds_max.z - info.bounds_min.z);
                        double free_vol = 0;
                        ctx.check(dc_scene_free_volume(ctx.get(), 4096, &free_vol), "dc_scene_free_volume");
                        std::printf("volume       %.1f m^3, free %.1f m^3 (%.0f%%)\n", vol, free_vol, 100 * free_vol / vol);
                        std::printf("hash         %016llx\n", static_cast<unsigned long long>(info.content_hash));
                        return 0;
                      };
                    }}};

}  // namespace
}  // namespace host
