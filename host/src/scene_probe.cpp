#include "scene_probe.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>

#include "command.hpp"

namespace host {

void probe_scene_file(const std::string& file, const dc_scene_settings& settings) {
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
}

}  // namespace host
