// Scenario files as the host validates them (host/src/scenario_keys.cpp). Invariants: bad
// JSON or a bad scenario is a HostError naming the file; nothing else escapes; an accepted
// document is accepted again after a dump/parse round trip.
#include <nlohmann/json.hpp>

#include "command.hpp"
#include "harness.hpp"
#include "scenario_keys.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto doc = nlohmann::json::parse(data, data + size, nullptr, /*allow_exceptions=*/false);
  if (doc.is_discarded()) return 0;
  try {
    host::validate_scenario(doc, "fuzz.json");
  } catch (const host::HostError& e) {
    FUZZ_CHECK(fuzz::contains(e.what(), "scenario 'fuzz.json'"), "error does not name the file: %s", e.what());
    return 0;
  }
  try {
    host::validate_scenario(nlohmann::json::parse(doc.dump()), "fuzz.json");
  } catch (const host::HostError& e) {
    FUZZ_CHECK(false, "accepted once, rejected after a round trip: %s", e.what());
  }
  return 0;
}
