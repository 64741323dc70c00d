#pragma once
// Host subcommands register themselves here (one file per command), so adding a command
// never touches main.cpp.
#include <CLI/CLI.hpp>

#include <array>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "dronecine/dronecine.h"

namespace host {

// The host's exit codes (shown by --help; docs/host.md).
constexpr int kExitOk = 0;        // done
constexpr int kExitFailed = 1;    // bad input (scenario, scene, option value) or a failed run, with a sentence
constexpr int kExitUsage = 2;     // the command line itself is wrong (unknown option, missing argument)
constexpr int kExitContact = 3;   // run/stress: a drone was inside its radius of something (safety report)
constexpr int kExitInternal = 4;  // an unexpected error: a bug, please report it with the command
constexpr const char* kExitCodes =
    "Exit codes: 0 done; 1 bad input or failed run (the message says what); 2 bad command line; "
    "3 a drone was inside its radius (run, stress); 4 internal error.";

// A host failure with a sentence for the user; main prints it and exits kExitFailed.
struct HostError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Command {
  std::string name;
  std::string help;
  // Adds options to the subcommand; returns the action run when it is chosen.
  std::function<std::function<int()>(CLI::App&)> setup;
};

std::vector<Command>& commands();
struct Register {
  explicit Register(Command c) { commands().push_back(std::move(c)); }
};

// Throws HostError with the library's sentence if s is not DC_OK.
void check(dc_context* ctx, dc_status s, const std::string& what);

// RAII owner of a context.
class Context {
 public:
  Context();
  ~Context() { dc_context_destroy(ctx_); }
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;
  dc_context* get() const { return ctx_; }
  void check(dc_status s, const std::string& what) const { host::check(ctx_, s, what); }

 private:
  dc_context* ctx_ = nullptr;
};

// "x,y,z" -> vec3, "x,y" -> vec2; throw HostError naming the option.
dc_vec3 parse_vec3(const std::string& text, const std::string& option);
dc_vec2 parse_vec2(const std::string& text, const std::string& option);
// Splits on sep, dropping empty parts.
std::vector<std::string> split(const std::string& s, char sep);
// "A;B" -> two values parsed by parse(text, option); anything else is a HostError.
template <typename T, typename F>
std::array<T, 2> parse_pair(const std::string& text, const std::string& option, F parse) {
  const auto parts = split(text, ';');
  if (parts.size() != 2) throw HostError(option + ": expected two entries separated by ';', got '" + text + "'");
  return {parse(parts[0], option), parse(parts[1], option)};
}

// Loads a scene file with the up axis guessed from the extension (.gltf/.glb/.fbx: Y up).
void load_scene(const Context& ctx, const std::string& path, int up_axis = -1);

}  // namespace host
