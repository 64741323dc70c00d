#include "framing/framing_library.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "common/error.hpp"

namespace dronecine::framing {

namespace {

using nlohmann::json;

Interval read_interval(const json& f, const char* key, const std::string& where, double lo_limit, double hi_limit,
                       double scale) {
  if (!f.contains(key)) fail(Status::BadFormat, where, ": missing \"", key, "\"");
  const json& v = f[key];
  if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number())
    fail(Status::BadFormat, where, ": \"", key, "\" must be [lo, hi] numbers, got ", v.dump());
  Interval i{v[0].get<double>(), v[1].get<double>()};
  if (!std::isfinite(i.lo) || !std::isfinite(i.hi)) fail(Status::BadFormat, where, ": \"", key, "\" is not finite");
  if (i.lo > i.hi) fail(Status::BadFormat, where, ": \"", key, "\" is inverted [", i.lo, ", ", i.hi, "]");
  if (i.lo == i.hi) fail(Status::BadFormat, where, ": \"", key, "\" is empty [", i.lo, ", ", i.hi, "]");
  if (i.lo < lo_limit || i.hi > hi_limit)
    fail(Status::BadFormat, where, ": \"", key, "\" [", i.lo, ", ", i.hi, "] leaves [", lo_limit, ", ", hi_limit, "]");
  return {i.lo * scale, i.hi * scale};
}

Framing read_framing(const json& f, size_t index) {
  std::ostringstream where;
  where << "framing " << index;
  if (!f.is_object()) fail(Status::BadFormat, where.str(), " is not an object");
  Framing out;
  if (!f.contains("name") || !f["name"].is_string() || f["name"].get<std::string>().empty())
    fail(Status::BadFormat, where.str(), ": needs a non-empty \"name\"");
  out.name = f["name"].get<std::string>();
  where << " ('" << out.name << "')";
  if (!f.contains("targets") || !f["targets"].is_number_integer())
    fail(Status::BadFormat, where.str(), ": needs \"targets\": 1 or 2");
  out.target_count = f["targets"].get<int>();
  if (out.target_count != 1 && out.target_count != 2)
    fail(Status::BadFormat, where.str(), ": unknown target count ", out.target_count, " (1 or 2)");
  if (out.target_count == 1) {
    if (f.contains("subject") && !f["subject"].is_string())
      fail(Status::BadFormat, where.str(), ": \"subject\" must be the string \"A\" or \"B\", got ", f["subject"].dump());
    const std::string subject = f.value("subject", std::string("A"));
    if (subject != "A" && subject != "B") fail(Status::BadFormat, where.str(), ": \"subject\" must be \"A\" or \"B\"");
    out.subject = subject == "A" ? 0 : 1;
    out.alpha = read_interval(f, "distance_m", where.str(), 1e-3, 1e3, 1.0);
  } else {
    out.alpha = read_interval(f, "alpha_deg", where.str(), 1e-3, 180 - 1e-3, geometry::kPi / 180);
  }
  out.phi = read_interval(f, "phi", where.str(), -1, 1, 1.0);
  out.theta = read_interval(f, "theta", where.str(), -1, 1, 1.0);
  return out;
}

}  // namespace

int FramingLibrary::find(const std::string& name) const {
  for (size_t i = 0; i < framings.size(); ++i)
    if (framings[i].name == name) return static_cast<int>(i);
  return -1;
}

FramingLibrary parse_framing_library(const std::string& text, const std::string& origin) {
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::exception& e) {
    fail(Status::BadFormat, "framing library ", origin, " is not valid JSON: ", e.what());
  }
  if (!doc.is_object() || !doc.contains("framings") || !doc["framings"].is_array())
    fail(Status::BadFormat, "framing library ", origin, " needs a \"framings\" array");
  if (doc.contains("version") && !doc["version"].is_number_integer())
    fail(Status::BadFormat, "framing library ", origin, ": \"version\" must be the integer 1, got ", doc["version"].dump());
  if (doc.value("version", 1) != 1) fail(Status::BadFormat, "framing library ", origin, ": unsupported version ", doc["version"].dump());
  FramingLibrary lib;
  std::set<std::string> names;
  try {
    for (size_t i = 0; i < doc["framings"].size(); ++i) {
      Framing f = read_framing(doc["framings"][i], i);
      if (!names.insert(f.name).second) fail(Status::BadFormat, "framing ", i, ": duplicate name '", f.name, "'");
      lib.framings.push_back(std::move(f));
    }
  } catch (const Error& e) {
    fail(e.status(), "framing library ", origin, ": ", e.what());
  }
  if (lib.framings.empty()) fail(Status::BadFormat, "framing library ", origin, " has no framings");
  return lib;
}

FramingLibrary load_framing_library(const std::string& path) {
  std::ifstream in(path);
  if (!in) fail(Status::Io, "framing library '", path, "' cannot be opened");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_framing_library(ss.str(), "'" + path + "'");
}

}  // namespace dronecine::framing
