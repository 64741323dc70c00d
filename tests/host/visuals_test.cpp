// The host's pictures: round ticks, the cairo image and its PNG round trip, TrueType text,
// top views that stay small, run videos (PNG frames, MP4 through ffmpeg when it is there) and
// report.html rendered by headless Chromium (skipped with a message when it is absent).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>

#include "command_output.hpp"
#include "draw.hpp"
#include "image.hpp"
#include "roadmap_host.hpp"
#include "run_loop.hpp"
#include "scenario.hpp"
#include "topview.hpp"
#include "video.hpp"

namespace host {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& tag) {
  const fs::path dir = fs::temp_directory_path() / ("dronecine_visuals_" + tag);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

bool is_round(double step) {
  const double m = step / std::pow(10.0, std::floor(std::log10(step) + 1e-12));
  return std::abs(m - 1) < 1e-9 || std::abs(m - 2) < 1e-9 || std::abs(m - 5) < 1e-9;
}

TEST(NiceTicks, AreRoundMultiplesInsideTheRange) {
  for (auto [lo, hi] : {std::pair{0.0, 23.96}, {0.0, 1.0}, {-3.2, 17.5}, {0.0, 0.0137}, {2.0, 2.5}, {-1.0, 1.0}}) {
    const auto t = nice_ticks(lo, hi, 6);
    ASSERT_GE(t.size(), 2u) << lo << ".." << hi;
    EXPECT_LE(t.size(), 7u);
    const double step = t[1] - t[0];
    EXPECT_TRUE(is_round(step)) << "step " << step;
    for (size_t i = 0; i < t.size(); ++i) {
      EXPECT_GE(t[i], lo - 1e-9);
      EXPECT_LE(t[i], hi + 1e-9);
      EXPECT_NEAR(std::remainder(t[i], step), 0.0, step * 1e-6) << t[i] << " is not a multiple of " << step;
    }
    EXPECT_LT(t.front() - lo, step + 1e-9) << "the first tick is within a step of the start";
  }
}

TEST(NiceTicks, LabelsCarryOnlyTheDecimalsTheStepNeeds) {
  EXPECT_EQ(tick_label(6.0, 2.0), "6");
  EXPECT_EQ(tick_label(0.5, 0.5), "0.5");
  EXPECT_EQ(tick_label(0.25, 0.05), "0.25");
  EXPECT_EQ(tick_label(12.0, 5.0), "12");
  // The framing-error plot of a 24 s run: no 5.99-style ticks.
  for (double v : nice_ticks(0, 23.96, 8)) EXPECT_EQ(tick_label(v, 5.0).find('.'), std::string::npos);
}

TEST(Image, PixelsRoundTripThroughPng) {
  Image img(37, 21, {10, 20, 30});
  img.set(3, 4, {250, 128, 1});
  img.set(36, 20, {0, 255, 0});
  img.set(-1, 5, {255, 255, 255});  // outside: ignored
  EXPECT_EQ(img.get(3, 4).r, 250);
  EXPECT_EQ(img.get(3, 4).g, 128);
  EXPECT_EQ(img.get(3, 4).b, 1);
  const fs::path file = scratch("png") / "img.png";
  img.save_png(file.string());
  cairo_surface_t* back = cairo_image_surface_create_from_png(file.string().c_str());
  ASSERT_EQ(cairo_surface_status(back), CAIRO_STATUS_SUCCESS);
  ASSERT_EQ(cairo_image_surface_get_width(back), 37);
  const auto* row = reinterpret_cast<const uint32_t*>(cairo_image_surface_get_data(back) + 4 * cairo_image_surface_get_stride(back));
  EXPECT_EQ(row[3] & 0xffffff, 0xfa8001u);
  EXPECT_EQ(row[0] & 0xffffff, 0x0a141eu);
  cairo_surface_destroy(back);
  EXPECT_THROW(img.save_png("/nonexistent-dir/x.png"), HostError);
}

TEST(Pen, DrawsMixedCaseTrueTypeText) {
  Image a(200, 40, {0, 0, 0}), b(200, 40, {0, 0, 0});
  {
    Pen pa(a.surface()), pb(b.surface());
    pa.text(4, 4, "Actor", {20, {255, 255, 255}, false, Anchor::TopLeft, 0, {}});
    pb.text(4, 4, "ACTOR", {20, {255, 255, 255}, false, Anchor::TopLeft, 0, {}});
    EXPECT_LT(pa.measure("Actor", 20, false).first, pa.measure("ACTOR", 20, false).first)
        << "lower case is narrower than capitals in a proportional font";
    EXPECT_GT(pa.measure("Actor", 20, true).first, pa.measure("Actor", 20, false).first * 1.01) << "bold is wider";
  }
  int lit = 0, grey = 0, differ = 0;
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 200; ++x) {
      const Rgb p = a.get(x, y);
      lit += p.r > 128;
      grey += p.r > 20 && p.r < 235;  // anti-aliased edges: an outline font, not a bitmap one
      differ += p.r != b.get(x, y).r;
    }
  EXPECT_GT(lit, 40);
  EXPECT_GT(grey, 20);
  EXPECT_GT(differ, 40) << "'Actor' and 'ACTOR' render differently (mixed case)";
}

TEST(Pen, RefusesAnUnwritableVectorFile) {
  EXPECT_THROW(VectorFile("/nonexistent-dir/x.svg", 10, 10), HostError);
}

// A short run of the default scenario with its roadmap cache in a private folder.
struct ShortRun {
  Scenario sc;
  Context ctx;
  std::unique_ptr<ScenarioRun> run;
  explicit ShortRun(const std::string& tag, double duration) {
    sc = load_scenario(std::string(DC_SAMPLES_DIR) + "/scenarios/default.json");
    sc.doc["roadmap"]["cache"] = (scratch(tag + "_cache") / "roadmap.dcrm").string();
    sc.doc["duration"] = duration;
    sc.doc["shots"] = nlohmann::json::array();
    run = std::make_unique<ScenarioRun>(ctx, sc, true);
    for (auto& d : run->drones()) d.samples.keep_history();  // as `run --video` does: videos render every tick
    while (!run->finished()) run->tick();
  }
};

TEST(TopView, StaysUnderAMegabyteWithAxesAndLegend) {
  ShortRun r("topview", 0.5);
  const fs::path file = scratch("topview") / "roadmap.svg";
  TopView view(r.ctx, file.string(), "Roadmap", {true, true});
  view.legend(Symbol::Line, {{255, 0, 0}, 2, 1, {}}, "a path");
  view.path({{1, 1, 1}, {5, 5, 1}}, {{255, 0, 0}, 2, 1, {}});
  view.finish();
  ASSERT_TRUE(fs::exists(file));
  EXPECT_LT(fs::file_size(file), 1u << 20) << "the roadmap is one raster image, not a circle per sphere";
  std::ifstream in(file);
  const std::string svg((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(svg.find("<image"), std::string::npos) << "the underlay is embedded";
  EXPECT_GT(roadmap_spheres(r.ctx).size(), 100u) << "and the roadmap it summarises is a real one";
}

TEST(Video, FramesFollowTheRunAndCarryTheOverlay) {
  ShortRun r("frames", 1.0);
  VideoOptions o;
  o.frames = (scratch("frames") / "frames").string();
  o.fps = 10;
  o.width = 320;
  o.height = 180;
  o.threads = 2;
  o.quiet = true;
  const auto info = write_video(r.ctx, *r.run, o, scratch("frames_out").string());
  double fps = 0;
  const auto times = frame_times(*r.run, 10, &fps);
  EXPECT_EQ(fps, 10);
  ASSERT_EQ(info["frames"].get<size_t>(), times.size());
  EXPECT_NEAR(static_cast<double>(times.size()), 1.0 * 10, 1.5);
  size_t pngs = 0;
  for (const auto& e : fs::directory_iterator(o.frames)) pngs += e.path().extension() == ".png";
  EXPECT_EQ(pngs, times.size() * r.run->drones().size());
  // Frames are the drone's camera at different times: the first and last differ.
  cairo_surface_t* first = cairo_image_surface_create_from_png((fs::path(o.frames) / "master_00000.png").string().c_str());
  char last_name[64];
  std::snprintf(last_name, sizeof last_name, "master_%05zu.png", times.size() - 1);
  cairo_surface_t* last = cairo_image_surface_create_from_png((fs::path(o.frames) / last_name).string().c_str());
  ASSERT_EQ(cairo_surface_status(first), CAIRO_STATUS_SUCCESS);
  ASSERT_EQ(cairo_surface_status(last), CAIRO_STATUS_SUCCESS);
  EXPECT_EQ(cairo_image_surface_get_width(first), 320);
  const auto* a = cairo_image_surface_get_data(first);
  const auto* b = cairo_image_surface_get_data(last);
  size_t differ = 0, n = static_cast<size_t>(cairo_image_surface_get_stride(first)) * 180;
  for (size_t i = 0; i < n; ++i) differ += a[i] != b[i];
  EXPECT_GT(differ, n / 100);
  cairo_surface_destroy(first);
  cairo_surface_destroy(last);

  // With the overlay, the requested screen positions are marked in yellow where they are.
  const auto& d = r.run->drones().front();
  FrameRenderer fr(r.ctx, *r.run, o);
  const auto frames = fr.render({times.back()});
  const dc_drone_output& out = d.samples.back().out;
  ASSERT_GT(out.framed_count, 0) << "the default scenario frames from t = 0";
  ShotCamera cam;
  cam.width = 320;
  cam.height = 180;
  const dc_vec2 px = screen_to_pixel(cam, out.framed_screen[0].x, out.framed_screen[0].y);
  const auto yellow_near = [&](const Image& img) {
    int n = 0;
    for (int dy = -3; dy <= 3; ++dy)
      for (int dx = -3; dx <= 3; ++dx) {
        const Rgb c = img.get(static_cast<int>(px.x) + dx, static_cast<int>(px.y) + dy);
        n += c.r > 200 && c.g > 180 && c.b < 120;
      }
    return n;
  };
  EXPECT_GE(yellow_near(frames[0][0]), 4) << "a yellow cross at the requested position";
  o.overlay = false;
  FrameRenderer plain(r.ctx, *r.run, o);
  const auto bare = plain.render({times.back()});
  EXPECT_EQ(yellow_near(bare[0][0]), 0) << "--no-overlay draws nothing";
}

TEST(Video, MissingFfmpegIsAClearError) {
  VideoOptions o;
  o.video = true;
  const char* old = std::getenv("PATH");
  const std::string saved = old ? old : "";
  ::setenv("PATH", "/nonexistent", 1);
  try {
    check_video_tools(o);
    ADD_FAILURE() << "no error without ffmpeg";
  } catch (const HostError& e) {
    EXPECT_NE(std::string(e.what()).find("ffmpeg"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("--frames"), std::string::npos) << e.what();
  }
  ::setenv("PATH", saved.c_str(), 1);
  o.video = false;
  o.frames = "x";
  ::setenv("PATH", "/nonexistent", 1);
  EXPECT_NO_THROW(check_video_tools(o)) << "PNG frames need no ffmpeg";
  ::setenv("PATH", saved.c_str(), 1);
}


TEST(Video, EncodesAnMp4PerDroneWithFfmpeg) {
  if (find_on_path("ffmpeg").empty() || find_on_path("ffprobe").empty())
    GTEST_SKIP() << "ffmpeg is not installed (Debian: apt-get install ffmpeg); MP4 encoding not tested";
  ShortRun r("mp4", 1.0);
  VideoOptions o;
  o.video = true;
  o.fps = 12;
  o.width = 320;
  o.height = 180;
  o.quiet = true;
  const fs::path dir = scratch("mp4_out");
  const auto info = write_video(r.ctx, *r.run, o, dir.string());
  const fs::path mp4 = dir / "master_camera.mp4";
  ASSERT_TRUE(fs::exists(mp4));
  const std::string probe = command_output("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
                                      "stream=nb_read_frames,width,height,codec_name -of csv=p=0 '" + mp4.string() + "'");
  EXPECT_EQ(probe, "h264,320,180," + std::to_string(info["frames"].get<int>()) + "\n") << "ffprobe says " << probe;
}

}  // namespace
}  // namespace host
