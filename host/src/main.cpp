// dronecine-host: the reference host. Every subcommand lives in its own cmd_*.cpp file.
#include <cstdio>

#include "command.hpp"

int main(int argc, char** argv) {
  CLI::App app{"dronecine-host: the reference host for the dronecine camera-drone planner"};
  app.require_subcommand(1);
  // Every option's --help line shows its default (subcommands inherit this).
  app.option_defaults()->always_capture_default();
  app.footer(host::kExitCodes);
  app.set_version_flag("--version", std::string("dronecine ") + dc_version_string());
  std::function<int()> action;
  for (auto& cmd : host::commands()) {
    CLI::App* sub = app.add_subcommand(cmd.name, cmd.help);
    sub->footer(host::kExitCodes);
    auto run = cmd.setup(*sub);
    sub->callback([run, &action] { action = run; });
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; every other command-line mistake is exit code 2.
    return app.exit(e) == 0 ? 0 : host::kExitUsage;
  }
  try {
    return action ? action() : host::kExitFailed;
  } catch (const host::HostError& e) {
    std::fprintf(stderr, "dronecine-host: %s\n", e.what());
    return host::kExitFailed;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dronecine-host: unexpected error: %s\n", e.what());
    return host::kExitInternal;
  }
}
