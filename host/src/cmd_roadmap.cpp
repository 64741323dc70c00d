// dronecine-host roadmap SCENE: build (or load from cache) the sphere roadmap, print its
// statistics and write a top-view SVG of its free-space coverage and graph (one raster
// underlay, so the file stays small however many spheres there are).
#include <cstdio>

#include "roadmap_host.hpp"
#include "topview.hpp"

namespace host {
namespace {

const Register reg{{"roadmap", "Build or load the visibility-aware sphere roadmap of a scene; statistics and a top-view SVG",
                    [](CLI::App& app) {
                      auto o = std::make_shared<RoadmapOptions>();
                      auto svg = std::make_shared<std::string>("roadmap.svg");
                      add_roadmap_options(app, *o);
                      app.add_option("--svg", *svg, "top-view SVG output ('' to skip)");
                      return [o, svg] {
                        Context ctx;
                        prepare_roadmap(ctx, *o);
                        dc_roadmap_stats st{};
                        st.size = sizeof st;
                        ctx.check(dc_roadmap_get_stats(ctx.get(), &st), "dc_roadmap_get_stats");
                        std::printf("scene            %s\n", o->scene.c_str());
                        std::printf("spheres          %d (mean radius %.2f m)\n", st.sphere_count, st.mean_sphere_radius);
                        std::printf("nodes (portals)  %d\n", st.node_count);
                        std::printf("edges            %d\n", st.edge_count);
                        std::printf("mean visibility  %.3f\n", st.mean_visibility);
                        std::printf("build/load time  %.2f s (cache outcome %d)\n", st.build_seconds, st.cache_outcome);
                        if (!svg->empty()) {
                          TopView view(ctx, *svg, "Roadmap of " + o->scene, {true, true});
                          view.finish();
                          std::printf("top view         %s\n", svg->c_str());
                        }
                        return 0;
                      };
                    }}};

}  // namespace
}  // namespace host
