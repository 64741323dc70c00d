#include "scene_probe.hpp"

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <mutex>
#include <optional>
#include <set>
#include <tuple>

#include "command.hpp"

namespace host {

namespace {

// The files (with their size, modification time and import settings) whose probe passed in this
// process. `stress --jobs N` loads the same scene for every episode on worker threads, and a
// fork from a multithreaded process copies one thread and every lock as it was: a child forked
// while another worker held an allocator lock waited on it forever, and so did the parent in
// waitpid (stress seed 1, 500 episodes, `--jobs 2`: episode 456 hung until its child was killed).
// Probed once, in the main thread before the workers start, a file is not probed again.
using ProbeKey = std::tuple<std::string, long long, long long, long long, int, double>;
std::mutex probed_mutex;
std::set<ProbeKey> probed;

std::optional<ProbeKey> key_of(const std::string& file, const dc_scene_settings& settings) {
  struct stat st {};
  if (::stat(file.c_str(), &st) != 0) return std::nullopt;
  return ProbeKey{file, static_cast<long long>(st.st_size), static_cast<long long>(st.st_mtim.tv_sec),
                  static_cast<long long>(st.st_mtim.tv_nsec), static_cast<int>(settings.up_axis), settings.scale};
}

}  // namespace

void probe_scene_file(const std::string& file, const dc_scene_settings& settings) {
  const auto key = key_of(file, settings);
  if (key) {
    const std::lock_guard<std::mutex> lock(probed_mutex);
    if (probed.count(*key)) return;
  }
  const pid_t child = fork();
  if (child < 0) throw HostError("cannot fork to check scene '" + file + "': " + std::strerror(errno));
  if (child == 0) {
    // Only the library runs here and _exit skips the parent's atexit handlers and buffers.
    dc_context* ctx = nullptr;
    int code = 2;
    if (dc_context_create(&ctx) == DC_OK) {
      code = dc_scene_load_file(ctx, file.c_str(), &settings) == DC_OK ? 0 : 1;
      dc_context_destroy(ctx);
    }
    _exit(code);
  }
  int status = 0;
  while (waitpid(child, &status, 0) < 0)
    if (errno != EINTR) throw HostError("waiting for the scene check of '" + file + "' failed: " + std::strerror(errno));
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    throw HostError("scene file '" + file + "' crashed the importer (signal " + std::to_string(sig) + ", " +
                    strsignal(sig) + "): the file is malformed; it was not loaded");
  }
  if (key) {
    const std::lock_guard<std::mutex> lock(probed_mutex);
    probed.insert(*key);
  }
}

}  // namespace host
