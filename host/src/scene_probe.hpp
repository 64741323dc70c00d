#pragma once
// Scene files are parsed by assimp, which on some malformed inputs (PLY) aborts the process
// with its own assertion instead of returning an error. The host therefore imports every
// scene once in a forked child first: if the child dies, the file is refused with a
// sentence and the host keeps running; only a file that imports cleanly is loaded in-process.
#include <string>

#include "dronecine/dronecine.h"

namespace host {

// Throws HostError if importing `file` with `settings` kills the importing process.
// A plain import error (exit status) is left to the in-process load, which names it.
void probe_scene_file(const std::string& file, const dc_scene_settings& settings);

}  // namespace host
