#include "video.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <thread>

namespace host {

namespace {

namespace fs = std::filesystem;

constexpr double kDeg = M_PI / 180;

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// One MP4 fed raw frames on ffmpeg's stdin.
class Encoder {
 public:
  Encoder(const std::string& ffmpeg, const std::string& file, int w, int h, double fps) : file_(file) {
    char size[32], rate[32];
    std::snprintf(size, sizeof size, "%dx%d", w, h);
    std::snprintf(rate, sizeof rate, "%.6g", fps);
    // yuv420p and even sizes play everywhere (browsers included); -crf 20 keeps scene edges clean.
    const std::string cmd = shell_quote(ffmpeg) + " -hide_banner -loglevel error -y -f rawvideo -pix_fmt bgr0 -s " + size +
                            " -r " + rate + " -i - -vf 'pad=ceil(iw/2)*2:ceil(ih/2)*2' -c:v libx264 -preset veryfast -crf 20 "
                            "-pix_fmt yuv420p -movflags +faststart " + shell_quote(file);
    pipe_ = ::popen(cmd.c_str(), "w");
    if (!pipe_) throw HostError("cannot start ffmpeg for '" + file + "'");
  }
  ~Encoder() {
    if (pipe_) ::pclose(pipe_);
  }
  void write(const Image& img) {
    const size_t row = static_cast<size_t>(img.width()) * 4;
    const uint8_t* d = img.data();
    for (int y = 0; y < img.height(); ++y)
      if (std::fwrite(d + static_cast<size_t>(y) * img.stride(), 1, row, pipe_) != row)
        throw HostError("ffmpeg stopped taking frames for '" + file_ + "' (its message is above)");
  }
  void close() {
    const int st = ::pclose(pipe_);
    pipe_ = nullptr;
    if (st != 0) throw HostError("ffmpeg failed to encode '" + file_ + "' (status " + std::to_string(st) + ")");
  }

 private:
  std::string file_;
  FILE* pipe_ = nullptr;
};

// The last sample at or before t (the first one before the recording starts).
const Sample* sample_at(const RunDrone& d, double t) {
  const std::vector<Sample>& h = d.samples.history();
  if (h.empty()) return nullptr;
  auto it = std::upper_bound(h.begin(), h.end(), t + 1e-9, [](double v, const Sample& s) { return v < s.t; });
  return it == h.begin() ? &*it : &*(it - 1);
}

struct Progress {
  bool on;
  std::chrono::steady_clock::time_point t0 = std::chrono::steady_clock::now();
  void show(size_t done, size_t total) const {
    if (!on) return;
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double rate = done > 0 ? done / s : 0, eta = rate > 0 ? (total - done) / rate : 0;
    const int width = 30, filled = static_cast<int>(width * done / std::max<size_t>(1, total));
    std::fprintf(stderr, "\rvideo      [%.*s%*s] %zu/%zu frames, %.1f frames/s, ETA %d:%02d ", filled,
                 "##############################", width - filled, "", done, total, rate, static_cast<int>(eta) / 60,
                 static_cast<int>(eta) % 60);
    if (done == total) std::fputc('\n', stderr);
    std::fflush(stderr);
  }
};

}  // namespace

std::string find_on_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  if (!path) return "";
  for (const auto& dir : split(path, ':')) {
    const std::string p = dir + "/" + name;
    if (::access(p.c_str(), X_OK) == 0) return p;
  }
  return "";
}

void add_video_options(CLI::App& app, VideoOptions& o) {
  app.add_flag("--video", o.video, "render every drone's camera into an MP4 per drone (+ side by side); needs ffmpeg");
  app.add_option("--frames", o.frames, "write the rendered frames as PNGs into this folder");
  app.add_option("--fps", o.fps, "video frame rate (default: one frame per tick)")->check(CLI::Range(0.0, 240.0));
  app.add_option_function<std::string>(
      "--video-size",
      [&o](const std::string& s) {
        int w = 0, h = 0;
        char x = 0;
        if (std::sscanf(s.c_str(), "%d%c%d", &w, &x, &h) != 3 || x != 'x' || w < 16 || h < 16 || w > 3840 || h > 2160)
          throw CLI::ValidationError("--video-size", "expected WIDTHxHEIGHT within 16x16..3840x2160, got '" + s + "'");
        o.width = w;
        o.height = h;
      },
      "video frame size WIDTHxHEIGHT (default 640x360)");
  app.add_flag("!--no-overlay", o.overlay, "plain frames: no requested positions, labels, status or time code");
  app.add_option("--render-threads", o.threads, "rendering threads (default: every core)")->check(CLI::Range(0, 256));
}

void check_video_tools(const VideoOptions& o) {
  if (o.video && find_on_path("ffmpeg").empty())
    throw HostError("--video needs ffmpeg on the PATH to encode MP4s (Debian: apt-get install ffmpeg); "
                    "--frames DIR writes the PNG frames without it");
}

Image contact_sheet(const std::vector<Image>& views) {
  if (views.empty()) return Image(1, 1);
  const int w = views[0].width(), h = views[0].height(), pad = 6;
  const int cols = views.size() > 1 ? 2 : 1, rows = static_cast<int>((views.size() + cols - 1) / cols);
  Image sheet(cols * w + (cols + 1) * pad, rows * h + (rows + 1) * pad, {25, 25, 25});
  for (size_t k = 0; k < views.size(); ++k)
    sheet.paste(views[k], pad + static_cast<int>(k % cols) * (w + pad), pad + static_cast<int>(k / cols) * (h + pad));
  return sheet;
}

struct FrameRenderer::Worker {
  Context ctx;
  std::vector<dc_obstacle_id> obstacles;
  double floor_z = 0;
};

FrameRenderer::FrameRenderer(const Context& ctx, const ScenarioRun& run, const VideoOptions& o)
    : run_(run), o_(o), framings_(framing_names(ctx)) {
  frame_times(run, o.fps, &fps_);
  const int n = o.threads > 0 ? o.threads : std::max(1u, std::thread::hardware_concurrency());
  for (int i = 0; i < n; ++i) {
    auto w = std::make_unique<Worker>();
    load_scenario_scene(w->ctx, run.scenario());
    dc_scene_info info{};
    info.size = sizeof info;
    w->ctx.check(dc_scene_get_info(w->ctx.get(), &info), "dc_scene_get_info");
    w->floor_z = info.floor_z;
    for (const auto& desc : run.obstacles_at(0)) {
      dc_obstacle_id id{};
      w->ctx.check(dc_obstacle_add(w->ctx.get(), &desc, &id), "adding an obstacle to a render context");
      w->obstacles.push_back(id);
    }
    workers_.push_back(std::move(w));
  }
}

FrameRenderer::~FrameRenderer() = default;

Image FrameRenderer::frame(Worker& w, double t, int drone) const {
  const RunDrone& d = run_.drones()[drone];
  const Sample* s = sample_at(d, t);
  ShotCamera cam;
  cam.width = o_.width;
  cam.height = o_.height;
  cam.fov_deg = d.settings.fov_h / kDeg;
  if (s) {
    cam.position = s->state.position;
    cam.yaw = s->state.yaw;  // gimbal-stabilised: body roll and pitch are not shown
    cam.tilt = s->gimbal_tilt;
  }
  std::vector<Prop> props;
  std::vector<ShotActor> actors;
  std::vector<dc_target_id> ids;
  for (size_t k = 0; k < run_.targets().size(); ++k) {
    const auto& tg = run_.targets()[k];
    const auto p = tg.track.position(t);
    Prop prop;
    prop.head = {p.x(), p.y(), p.z()};
    prop.floor_z = w.floor_z;
    prop.colour = actor_colour(static_cast<int>(k));
    props.push_back(prop);
    actors.push_back({tg.name, prop.head, prop.colour});
    ids.push_back(tg.id);
  }
  for (size_t k = 0; k < run_.drones().size(); ++k) {
    if (static_cast<int>(k) == drone) continue;
    if (const Sample* o = sample_at(run_.drones()[k], t)) {
      Prop prop;
      prop.kind = Prop::Drone;
      prop.head = o->state.position;
      prop.colour = {30, 30, 30};
      props.push_back(prop);
    }
  }
  Image img = host::render(w.ctx, cam, props);
  if (o_.overlay && s) {
    ShotOverlay ov = overlay_of(d.name, s->out, framings_, actors, ids);
    ov.time = timecode(t, fps_);
    draw_overlay(img, cam, ov);
  }
  return img;
}

std::vector<std::vector<Image>> FrameRenderer::render(const std::vector<double>& times) {
  std::vector<std::vector<Image>> out(times.size());
  std::atomic<size_t> next{0};
  std::vector<std::string> errors(workers_.size());
  const auto work = [&](size_t wi) {
    Worker& w = *workers_[wi];
    try {
      for (size_t k; (k = next++) < times.size();) {
        const auto obstacles = run_.obstacles_at(times[k]);
        for (size_t i = 0; i < obstacles.size() && i < w.obstacles.size(); ++i)
          w.ctx.check(dc_obstacle_set_pose(w.ctx.get(), w.obstacles[i], obstacles[i].centre, obstacles[i].yaw, dc_vec3{0, 0, 0}), "moving an obstacle");
        for (size_t d = 0; d < run_.drones().size(); ++d) out[k].push_back(frame(w, times[k], static_cast<int>(d)));
      }
    } catch (const std::exception& e) {
      errors[wi] = e.what();  // no exception leaves a thread; the first one is rethrown below
      next = times.size();
    }
  };
  std::vector<std::thread> threads;
  for (size_t i = 1; i < workers_.size(); ++i) threads.emplace_back(work, i);
  work(0);
  for (auto& t : threads) t.join();
  for (const auto& e : errors)
    if (!e.empty()) throw HostError("rendering the video: " + e);
  return out;
}

std::vector<double> frame_times(const ScenarioRun& run, double fps, double* used_fps) {
  std::vector<double> ticks;
  for (const auto& s : run.drones().front().samples.history()) ticks.push_back(s.t);
  if (fps <= 0) {
    // The tick rate: the median tick (a flight's ticks jitter around its control rate).
    std::vector<double> dts;
    for (size_t i = 1; i < ticks.size(); ++i) dts.push_back(ticks[i] - ticks[i - 1]);
    std::nth_element(dts.begin(), dts.begin() + dts.size() / 2, dts.end());
    fps = dts.empty() || !(dts[dts.size() / 2] > 0) ? 30 : 1 / dts[dts.size() / 2];
    fps = std::round(fps * 1000) / 1000;
  }
  *used_fps = fps;
  std::vector<double> out;
  if (ticks.empty()) return out;
  for (double t = ticks.front(); t <= ticks.back() + 1e-9; t = ticks.front() + out.size() / fps) out.push_back(t);
  return out;
}

nlohmann::json write_video(const Context& ctx, const ScenarioRun& run, const VideoOptions& o, const std::string& out_dir) {
  for (const auto& d : run.drones())
    if (!d.samples.empty() && d.samples.history().empty())
      throw HostError("rendering the video: drone '" + d.name + "' kept no history (call samples.keep_history() before the run)");
  check_video_tools(o);
  FrameRenderer renderer(ctx, run, o);
  double fps = 30;
  const auto times = frame_times(run, o.fps, &fps);
  const auto& drones = run.drones();
  const bool several = drones.size() > 1;
  nlohmann::json files = nlohmann::json::array();
  std::vector<std::unique_ptr<Encoder>> enc;
  const std::string ffmpeg = find_on_path("ffmpeg");
  const auto sheet_size = [&] {
    std::vector<Image> v(drones.size(), Image(o.width, o.height));
    const Image s = contact_sheet(v);
    return std::pair<int, int>{s.width(), s.height()};
  }();
  // A broken pipe must be an error message, not a signal that kills the host.
  const auto old_pipe = std::signal(SIGPIPE, SIG_IGN);
  if (o.video) {
    for (const auto& d : drones) {
      files.push_back((fs::path(out_dir) / (d.name + "_camera.mp4")).string());
      enc.push_back(std::make_unique<Encoder>(ffmpeg, files.back(), o.width, o.height, fps));
    }
    if (several) {
      files.push_back((fs::path(out_dir) / "side_by_side.mp4").string());
      enc.push_back(std::make_unique<Encoder>(ffmpeg, files.back(), sheet_size.first, sheet_size.second, fps));
    }
  }
  if (!o.frames.empty()) fs::create_directories(o.frames);
  Progress bar{!o.quiet && ::isatty(STDERR_FILENO)};
  const auto t0 = std::chrono::steady_clock::now();
  // Batches a few frames per thread deep: enough to keep every core busy, few enough in memory.
  const size_t batch = static_cast<size_t>(renderer.threads()) * 4;
  try {
    for (size_t k0 = 0; k0 < times.size(); k0 += batch) {
      const std::vector<double> ts(times.begin() + k0, times.begin() + std::min(times.size(), k0 + batch));
      const auto frames = renderer.render(ts);
      for (size_t k = 0; k < frames.size(); ++k) {
        for (size_t d = 0; d < drones.size(); ++d) {
          if (o.video) enc[d]->write(frames[k][d]);
          if (!o.frames.empty()) {
            char name[64];
            std::snprintf(name, sizeof name, "_%05zu.png", k0 + k);
            frames[k][d].save_png((fs::path(o.frames) / (drones[d].name + name)).string());
          }
        }
        if (o.video && several) enc.back()->write(contact_sheet(frames[k]));
      }
      bar.show(k0 + ts.size(), times.size());
    }
    for (auto& e : enc) e->close();
  } catch (...) {
    std::signal(SIGPIPE, old_pipe);
    throw;
  }
  std::signal(SIGPIPE, old_pipe);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return {{"files", files},
          {"frames_dir", o.frames},
          {"frames", times.size()},
          {"fps", fps},
          {"size", {o.width, o.height}},
          {"overlay", o.overlay},
          {"render_threads", renderer.threads()},
          {"seconds", s},
          {"frames_per_second", s > 0 ? times.size() * drones.size() / s : 0.0}};
}

}  // namespace host
