#pragma once
// A scenario from samples/scenarios/ with its roadmap cache moved to a private folder (per
// tag), so tests running in parallel never share a cache file.
#include <filesystem>
#include <string>

#include "scenario.hpp"

namespace dctest {

inline host::Scenario sample_scenario(const std::string& name, const std::string& tag) {
  namespace fs = std::filesystem;
  host::Scenario sc = host::load_scenario(std::string(DC_SAMPLES_DIR) + "/scenarios/" + name);
  const fs::path dir = fs::temp_directory_path() / ("dronecine_test_" + tag);
  fs::create_directories(dir);
  sc.doc["roadmap"]["cache"] = (dir / "roadmap.dcrm").string();
  return sc;
}

}  // namespace dctest
