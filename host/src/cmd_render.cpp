// dronecine-host render SCENE --from X,Y,Z --look-at X,Y,Z --fov DEG -o shot.png
#include <cstdio>

#include "render.hpp"

namespace host {
namespace {

const Register reg{{"render", "Render a picture of a scene from a viewpoint (Embree ray casting)",
                    [](CLI::App& app) {
                      struct Opts {
                        std::string scene, from = "1,1,1.7", at = "5,5,1", out = "shot.png";
                        double fov = 90;
                        int width = 960, height = 540, up = -1;
                      };
                      auto o = std::make_shared<Opts>();
                      app.add_option("scene", o->scene, "scene file")->required();
                      app.add_option("--from", o->from, "camera position X,Y,Z (m)");
                      app.add_option("--look-at", o->at, "point looked at X,Y,Z (m)");
                      app.add_option("--fov", o->fov, "horizontal field of view (degrees)");
                      app.add_option("--width", o->width, "image width (pixels)");
                      app.add_option("--height", o->height, "image height (pixels)");
                      app.add_option("--up", o->up, "asset up axis: 0 = Z, 1 = Y (default: from extension)");
                      app.add_option("-o,--output", o->out, "PNG file to write");
                      return [o] {
                        Context ctx;
                        load_scene(ctx, o->scene, o->up);
                        ShotCamera cam;
                        cam.fov_deg = o->fov;
                        cam.width = o->width;
                        cam.height = o->height;
                        look_at(cam, parse_vec3(o->from, "--from"), parse_vec3(o->at, "--look-at"));
                        render(ctx, cam).save_png(o->out);
                        std::printf("wrote %s (%dx%d)\n", o->out.c_str(), cam.width, cam.height);
                        return 0;
                      };
                    }}};

}  // namespace
}  // namespace host
