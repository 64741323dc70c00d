// dronecine-host schema: prints the scenario file's JSON Schema (draft 2020-12), generated
// from the key table in scenario_keys.cpp; samples/scenarios/scenario.schema.json is its output.
#include <cstdio>

#include "command.hpp"
#include "scenario_keys.hpp"

namespace host {
namespace {

const Register reg{{"schema", "Print the JSON Schema of scenario files (samples/scenarios/scenario.schema.json)",
                    [](CLI::App&) {
                      return [] {
                        std::printf("%s\n", scenario_schema().dump(2).c_str());
                        return 0;
                      };
                    }}};

}  // namespace
}  // namespace host
