#include "dronecine_hw/drone_config.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

namespace dronecine::hw {

namespace {

// One limit: its key suffix, the factor from SI to the wire unit and the range in SI units.
struct LimitKey {
  const char* name;  // "euler_angle_max": current key control:NAME, stored control:indoor_NAME ...
  double to_wire;
  double lo, hi;
  bool integer;
};

constexpr LimitKey kTilt{"euler_angle_max", 1.0, kMaxTiltRange[0], kMaxTiltRange[1], false};
constexpr LimitKey kVz{"control_vz_max", 1000.0, kVerticalSpeedRange[0], kVerticalSpeedRange[1], true};
constexpr LimitKey kYaw{"control_yaw", 1.0, kYawRateRange[0], kYawRateRange[1], false};
constexpr LimitKey kSwitched[] = {kTilt, kVz, kYaw};

std::string wire(const LimitKey& k, double si) {
  char buf[32];
  if (k.integer) std::snprintf(buf, sizeof buf, "%ld", std::lround(si * k.to_wire));
  else std::snprintf(buf, sizeof buf, "%.6f", si * k.to_wire);
  return buf;
}

std::optional<double> number(const std::string& text) {
  if (text.empty()) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

// Slack for values that went through the wire's text form.
constexpr double kRangeSlack = 1e-9;

// A tilt of 0 would leave PCMD without effect: a range starting at 0 is open there.
bool in_range(const LimitKey& k, double si) {
  const bool above = k.lo > 0 ? si >= k.lo - kRangeSlack : si > 0;
  return above && si <= k.hi + kRangeSlack;
}

bool altitude_ok(double m) {
  return (m >= kAltitudeRange[0] - kRangeSlack && m <= kAltitudeRange[1] + kRangeSlack) ||
         std::abs(m - kAltitudeUnlimited) < kRangeSlack;
}

std::string range_text(const LimitKey& k) {
  return (k.lo > 0 ? "[" : "(") + wire(k, k.lo) + ", " + wire(k, k.hi) + "]";
}

}  // namespace

void validate(const DroneLimits& l) {
  auto check = [](const LimitKey& k, double v, const char* field) {
    if (!std::isfinite(v) || !in_range(k, v))
      throw std::invalid_argument(std::string("DroneLimits.") + field + " = " + std::to_string(v) +
                                  " is outside the AR.Drone's range for control:" + k.name + " " + range_text(k) +
                                  (k.integer ? " mm/s" : ""));
  };
  check(kTilt, l.max_tilt, "max_tilt");
  check(kVz, l.max_vertical_speed, "max_vertical_speed");
  check(kYaw, l.max_yaw_rate, "max_yaw_rate");
  if (!std::isfinite(l.altitude_max) || !altitude_ok(l.altitude_max))
    throw std::invalid_argument("DroneLimits.altitude_max = " + std::to_string(l.altitude_max) +
                                " m is outside the AR.Drone's range for control:altitude_max (0.5 to 5 m, or 10 for no limit)");
}

std::vector<std::pair<std::string, std::string>> config_entries(const DroneLimits& l) {
  validate(l);
  return {{"control:outdoor", l.outdoor ? "TRUE" : "FALSE"},
          {"control:euler_angle_max", wire(kTilt, l.max_tilt)},
          {"control:control_vz_max", wire(kVz, l.max_vertical_speed)},
          {"control:control_yaw", wire(kYaw, l.max_yaw_rate)},
          {"control:altitude_max", std::to_string(std::lround(l.altitude_max * 1000))}};
}

// Factory values as the SDK's default configuration has them (indoor 12 deg, 700 mm/s,
// 100 deg/s; outdoor 20 deg, 1000 mm/s, 200 deg/s; 3 m ceiling).
FirmwareSettings::FirmwareSettings() {
  values_ = {{"control:outdoor", "FALSE"},
             {"control:indoor_euler_angle_max", "0.210000"},
             {"control:indoor_control_vz_max", "700"},
             {"control:indoor_control_yaw", "1.750000"},
             {"control:outdoor_euler_angle_max", "0.350000"},
             {"control:outdoor_control_vz_max", "1000"},
             {"control:outdoor_control_yaw", "3.490000"},
             {"control:euler_angle_max", "0.210000"},
             {"control:control_vz_max", "700"},
             {"control:control_yaw", "1.750000"},
             {"control:altitude_max", "3000"},
             {"general:navdata_demo", "FALSE"}};
}

std::optional<std::string> FirmwareSettings::get(const std::string& key) const {
  auto it = values_.find(key);
  if (it == values_.end()) return std::nullopt;
  return it->second;
}

std::optional<std::string> FirmwareSettings::set(const std::string& key, const std::string& value) {
  const bool outdoor = values_["control:outdoor"] == "TRUE";
  if (key == "control:outdoor") {
    if (value != "TRUE" && value != "FALSE") return "control:outdoor must be TRUE or FALSE, got '" + value + "'";
    values_[key] = value;
    // The guide: setting the flag loads the corresponding indoor/outdoor limits.
    const std::string set = value == "TRUE" ? "outdoor_" : "indoor_";
    for (const auto& k : kSwitched) values_[std::string("control:") + k.name] = values_["control:" + set + k.name];
    return std::nullopt;
  }
  if (key == "control:altitude_max") {
    auto v = number(value);
    if (!v || !altitude_ok(*v / 1000))
      return "control:altitude_max must be 500 to 5000 mm, or 10000 for no limit, got '" + value + "'";
    values_[key] = value;
    return std::nullopt;
  }
  for (const auto& k : kSwitched) {
    const std::string current = std::string("control:") + k.name;
    const std::string indoor = std::string("control:indoor_") + k.name, outdoor_key = std::string("control:outdoor_") + k.name;
    if (key != current && key != indoor && key != outdoor_key) continue;
    auto v = number(value);
    if (!v || !in_range(k, *v / k.to_wire))
      return key + " must be a number in " + range_text(k) + ", got '" + value + "'";
    values_[key] = value;
    // The current value also becomes the active set's stored one, and a stored value of the
    // active set becomes current.
    const std::string active = outdoor ? outdoor_key : indoor;
    if (key == current) values_[active] = value;
    else if (key == active) values_[current] = value;
    return std::nullopt;
  }
  values_[key] = value;
  return std::nullopt;
}

DroneLimits FirmwareSettings::limits() const {
  auto v = [this](const std::string& key) { return *number(values_.at(key)); };
  DroneLimits l;
  l.max_tilt = v("control:euler_angle_max");
  l.max_vertical_speed = v("control:control_vz_max") / 1000;
  l.max_yaw_rate = v("control:control_yaw");
  l.altitude_max = v("control:altitude_max") / 1000;
  l.outdoor = values_.at("control:outdoor") == "TRUE";
  return l;
}

}  // namespace dronecine::hw
