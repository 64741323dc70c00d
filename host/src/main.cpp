// dronecine-host: the reference host. Every subcommand lives in its own cmd_*.cpp file.
#include <cstdio>

#include "command.hpp"

int main(int argc, char** argv) {
  CLI::App app{"dronecine-host: the reference host for the dronecine camera-drone planner"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("dronecine ") + dc_version_string());
  std::function<int()> action;
  for (auto& cmd : host::commands()) {
    CLI::App* sub = app.add_subcommand(cmd.name, cmd.help);
    auto run = cmd.setup(*sub);
    sub->callback([run, &action] { action = run; });
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    return action ? action() : 1;
  } catch (const host::HostError& e) {
    std::fprintf(stderr, "dronecine-host: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dronecine-host: unexpected error: %s\n", e.what());
    return 1;
  }
}
