// The scenario key table, the JSON Schema generated from it and the shipped scenarios agree.
// The schema is checked by an independent (minimal) JSON Schema validator written here, so
// a scenario the host accepts but the schema rejects, or the reverse, is caught.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include "command.hpp"
#include "scenario_keys.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const fs::path kScenarios = fs::path(DC_SAMPLES_DIR) / "scenarios";

json read_json(const fs::path& p) {
  std::ifstream in(p);
  return json::parse(in);
}

// The subset of JSON Schema 2020-12 the generator uses. Returns "" or the first violation.
std::string violation(const json& schema, const json& v, const std::string& at) {
  if (schema.contains("not")) return "\"" + at + "\" is not allowed";
  if (schema.contains("type")) {
    const std::string t = schema["type"];
    const bool ok = (t == "object" && v.is_object()) || (t == "array" && v.is_array()) || (t == "string" && v.is_string()) ||
                    (t == "boolean" && v.is_boolean()) || (t == "number" && v.is_number()) ||
                    (t == "integer" && v.is_number_integer());
    if (!ok) return at + ": not of type " + t;
  }
  if (schema.contains("enum") && std::find(schema["enum"].begin(), schema["enum"].end(), v) == schema["enum"].end())
    return at + ": not in enum";
  if (v.is_number()) {
    const double x = v.get<double>();
    if (schema.contains("minimum") && x < schema["minimum"].get<double>()) return at + ": below minimum";
    if (schema.contains("exclusiveMinimum") && x <= schema["exclusiveMinimum"].get<double>()) return at + ": not above exclusiveMinimum";
    if (schema.contains("maximum") && x > schema["maximum"].get<double>()) return at + ": above maximum";
  }
  if (v.is_array()) {
    if (schema.contains("minItems") && v.size() < schema["minItems"].get<size_t>()) return at + ": too few items";
    if (schema.contains("maxItems") && v.size() > schema["maxItems"].get<size_t>()) return at + ": too many items";
    if (schema.contains("items"))
      for (size_t i = 0; i < v.size(); ++i)
        if (auto e = violation(schema["items"], v[i], at + "[" + std::to_string(i) + "]"); !e.empty()) return e;
  }
  if (v.is_object()) {
    for (const auto& r : schema.value("required", json::array()))
      if (!v.contains(r.get<std::string>())) return at + ": missing " + r.get<std::string>();
    for (const auto& [k, x] : v.items()) {
      const auto& props = schema.value("properties", json::object());
      if (!props.contains(k)) {
        if (schema.value("additionalProperties", true) == false) return at + "." + k + ": additional property";
        continue;
      }
      if (auto e = violation(props[k], x, at + "." + k); !e.empty()) return e;
    }
  }
  return "";
}

std::vector<fs::path> shipped_scenarios() {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(kScenarios))
    if (e.path().extension() == ".json" && e.path().filename() != "scenario.schema.json") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

TEST(ScenarioSchema, ShippedSchemaIsGenerated) {
  EXPECT_EQ(read_json(kScenarios / "scenario.schema.json"), host::scenario_schema())
      << "regenerate: build/host/dronecine-host schema > samples/scenarios/scenario.schema.json";
}

TEST(ScenarioSchema, EveryShippedScenarioValidatesAgainstTheSchemaAndTheHost) {
  const json schema = read_json(kScenarios / "scenario.schema.json");
  auto files = shipped_scenarios();
  ASSERT_GE(files.size(), 5u);
  // The scenarios kept under tests/ (the fuzzer's seeds) are scenarios too.
  for (const auto& e : fs::directory_iterator(fs::path(DC_SAMPLES_DIR) / "../tests/fuzz/corpus/scenario")) files.push_back(e.path());
  for (const auto& f : files) {
    const json doc = read_json(f);
    EXPECT_EQ(violation(schema, doc, "$"), "") << f;
    EXPECT_NO_THROW(host::validate_scenario(doc, f.string())) << f;
  }
}

// The scenarios `stress` generates are validated on every episode it runs; here a few are
// written out (--episode K writes OUTPUT.scenario.json) and checked against the schema too.
TEST(ScenarioSchema, StressScenariosValidate) {
  const json schema = read_json(kScenarios / "scenario.schema.json");
  const fs::path dir = fs::temp_directory_path() / "dronecine_test_stress_schema";
  fs::create_directories(dir);
  for (int k : {0, 3, 7}) {
    const std::string out = (dir / ("ep" + std::to_string(k) + ".json")).string();
    const std::string cmd = std::string(DC_BINARY_DIR) + "/host/dronecine-host stress --episode " + std::to_string(k) +
                            " --seed 5 --duration 2 --samples " + DC_SAMPLES_DIR + " -o " + out + " > /dev/null 2>&1";
    const int rc = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(rc)) << cmd;
    ASSERT_NE(WEXITSTATUS(rc), 1) << "stress refused its own episode " << k << ": " << cmd;  // 3 is a contact, not a refusal
    const json doc = read_json(out + ".scenario.json");
    EXPECT_EQ(violation(schema, doc, "$"), "") << out;
    EXPECT_NO_THROW(host::validate_scenario(doc, out)) << out;
  }
}

// What the host refuses by key and type, the schema refuses too.
TEST(ScenarioSchema, SchemaAndValidatorAgreeOnBadKeysAndTypes) {
  const json schema = read_json(kScenarios / "scenario.schema.json");
  const json base = read_json(kScenarios / "default.json");
  const std::vector<std::pair<std::string, json>> edits = {
      {"/drones/0/fov", 60},          {"/drones/0/fov_deg", "wide"},       {"/drones/0/role", "boss"},
      {"/drones/0/radius", 100},      {"/wind_gusts", 1e6},                {"/drones/0/tilt_deg", json::array({1})},
      {"/scene/up_axis", "x"},        {"/timeline/0/framing/thetaa", 0.5}, {"/obstacles/0/yaw", 0.5},
      {"/targets/0/loop", "yes"},     {"/shots/0/t", "soon"},              {"/dt", 0},
  };
  for (const auto& [pointer, value] : edits) {
    json d = base;
    d[json::json_pointer(pointer)] = value;
    EXPECT_NE(violation(schema, d, "$"), "") << pointer;
    EXPECT_THROW(host::validate_scenario(d, "edited.json"), host::HostError) << pointer;
  }
}

TEST(ScenarioSchema, KeyTableIsWellFormed) {
  std::set<std::string> paths;
  for (const auto& k : host::scenario_keys()) {
    const std::string p(k.path);
    EXPECT_TRUE(paths.insert(p).second) << "duplicate row " << p;
    const size_t dot = p.rfind('.');
    if (dot == std::string::npos) continue;
    std::string parent = p.substr(0, dot);
    const bool list = parent.size() > 2 && parent.compare(parent.size() - 2, 2, "[]") == 0;
    if (list) parent.resize(parent.size() - 2);
    const auto it = std::find_if(host::scenario_keys().begin(), host::scenario_keys().end(),
                                 [&](const auto& r) { return r.path == parent; });
    ASSERT_NE(it, host::scenario_keys().end()) << p << " has no parent row";
    EXPECT_EQ(it->type, list ? host::KeyType::ObjectList : host::KeyType::Object) << p;
    EXPECT_FALSE(k.doc.empty()) << p;
  }
}

TEST(ScenarioSchema, ClosestKeyIsSuggested) {
  json d = read_json(kScenarios / "default.json");
  d["drones"][0]["max_sped"] = 1.0;
  try {
    host::validate_scenario(d, "typo.json");
    FAIL() << "accepted a misspelt key";
  } catch (const host::HostError& e) {
    EXPECT_NE(std::string(e.what()).find("drones[0].max_sped"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("did you mean \"max_speed\""), std::string::npos) << e.what();
  }
  EXPECT_EQ(host::edit_distance("thetaa", "theta"), 1u);
  EXPECT_EQ(host::edit_distance("", "abc"), 3u);
}

}  // namespace
