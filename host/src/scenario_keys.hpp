#pragma once
// The scenario file's keys, in one table (scenario_keys.cpp): the validator, the JSON
// Schema (`dronecine-host schema`) and the docs all come from it. Registering a key is one
// row there; see docs/host.md "Adding a scenario key".
#include <nlohmann/json.hpp>

#include <limits>
#include <string>
#include <string_view>
#include <vector>

namespace host {

enum class KeyType {
  Number,
  Integer,
  String,
  Bool,
  Vec3,        // [x, y, z]
  Range,       // [lo, hi], lo <= hi
  Vec2List,    // [[x, y], ...]
  Vec3List,    // [[x, y, z], ...]
  StringList,  // ["a", ...]
  Object,      // its keys are rows "parent.key"
  ObjectList,  // [{...}, ...]; its keys are rows "parent[].key"
};

constexpr double kNoLimit = std::numeric_limits<double>::infinity();

struct KeySpec {
  std::string_view path;  // "drones[].fov_deg": [] is "every element of the array"
  KeyType type;
  std::string_view doc;           // one line, units included
  std::string_view def = {};      // default as shown in docs ("" = none / required)
  double lo = -kNoLimit, hi = kNoLimit;  // inclusive numeric range (numbers, vectors, lists)
  std::string_view choices = {};  // "master|slave": the only strings allowed
  bool required = false;
  std::string_view renamed_to = {};  // an old key: rejected with a hint to the new one
  bool lo_open = false;              // lo itself excluded ("> 0")
};

const std::vector<KeySpec>& scenario_keys();

// Throws HostError "scenario 'FILE': PATH: what is wrong" for the first unknown key
// (with the closest known one), wrong type, value out of range, unknown choice or missing
// required key. Semantic checks that need more than one key live in check_scenario_semantics.
void validate_scenario(const nlohmann::json& doc, const std::string& file);
// Duplicate names, master count, timeline references: checks across keys.
void check_scenario_semantics(const nlohmann::json& doc, const std::string& file);

// A JSON Schema (draft 2020-12) of the table; samples/scenarios/scenario.schema.json is this.
nlohmann::json scenario_schema();

// Edit distance, for "did you mean".
size_t edit_distance(std::string_view a, std::string_view b);

}  // namespace host
