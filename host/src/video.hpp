#pragma once
// Videos of a shoot: every drone's camera rendered along the recorded samples of a run (the
// simulator's or a flight's), at every tick or a chosen frame rate, as an MP4 per drone plus
// a side-by-side one (Debian's ffmpeg encodes), or as PNG frames. Rendering runs on worker
// threads, each with its own scene-only context (a context is used by one thread at a time).
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "image.hpp"
#include "run_loop.hpp"
#include "shot.hpp"

namespace host {

struct VideoOptions {
  bool video = false;      // encode MP4s (needs ffmpeg)
  std::string frames;      // also (or instead) write PNG frames into this folder
  double fps = 0;          // 0: one frame per tick
  int width = 640, height = 360;
  bool overlay = true;     // requested positions, actor labels, mode and plan status, time code
  int threads = 0;         // 0: every core
  bool quiet = false;      // no progress bar
  bool wanted() const { return video || !frames.empty(); }
};

// Adds --video, --frames, --fps, --video-size, --no-overlay, --render-threads to a command.
void add_video_options(CLI::App& app, VideoOptions& o);
// Throws HostError with what to do when o.video is asked for and ffmpeg is not on the PATH.
void check_video_tools(const VideoOptions& o);
// The path of an executable on PATH, or "" when there is none.
std::string find_on_path(const std::string& name);

// Every drone's view side by side, two columns (the contact sheet and the side-by-side video).
Image contact_sheet(const std::vector<Image>& views);

// Renders frames of every drone of a finished run at chosen times.
class FrameRenderer {
 public:
  FrameRenderer(const Context& ctx, const ScenarioRun& run, const VideoOptions& o);
  ~FrameRenderer();
  int threads() const { return static_cast<int>(workers_.size()); }
  // frames[k][d]: drone d's view at times[k], rendered on all threads.
  std::vector<std::vector<Image>> render(const std::vector<double>& times);

 private:
  struct Worker;
  Image frame(Worker& w, double t, int drone) const;
  const ScenarioRun& run_;
  VideoOptions o_;
  std::vector<std::string> framings_;
  double fps_ = 30;
  std::vector<std::unique_ptr<Worker>> workers_;
};

// The frame times of a run's video: from its first to its last sample at fps (0: the tick rate).
std::vector<double> frame_times(const ScenarioRun& run, double fps, double* used_fps);

// Renders and writes the video(s) and/or frames into out_dir; returns what it wrote (for
// report.json: files, frame count, fps, seconds, frames per second rendered).
nlohmann::json write_video(const Context& ctx, const ScenarioRun& run, const VideoOptions& o, const std::string& out_dir);

}  // namespace host
