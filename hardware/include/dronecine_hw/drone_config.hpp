#pragma once
// The AR.Drone 2.0 flight limits set with AT*CONFIG (guide chapter 8, "control:" keys), for
// the link that sends them and the emulator that honours them. Values on the wire are text:
// radians for the tilt, millimetres (per second) for the vertical speed and the altitude.
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace dronecine::hw {

// SI units. Defaults are the drone's factory indoor configuration.
struct DroneLimits {
  double max_tilt = 0.21;           // rad, control:euler_angle_max (roll and pitch at PCMD 1)
  double max_vertical_speed = 0.7;  // m/s, control:control_vz_max
  double max_yaw_rate = 1.75;       // rad/s, control:control_yaw
  double altitude_max = 3.0;        // m above the take-off floor, control:altitude_max
  bool outdoor = false;             // control:outdoor (selects the indoor/outdoor stored set)
};

// The guide's recommended ranges; values outside them "may cause instability", so the link
// refuses to send them and the emulator refuses to apply them.
inline constexpr double kMaxTiltRange[2] = {0.0, 0.52};         // rad (30 degrees)
inline constexpr double kVerticalSpeedRange[2] = {0.2, 2.0};    // m/s (200-2000 mm/s)
inline constexpr double kYawRateRange[2] = {0.7, 6.11};         // rad/s (40-350 deg/s)
inline constexpr double kAltitudeRange[2] = {0.5, 5.0};         // m; 10 m means "no limit"
inline constexpr double kAltitudeUnlimited = 10.0;

// Throws std::invalid_argument naming the field, its value and the allowed range.
void validate(const DroneLimits& l);

// The AT*CONFIG key/value pairs for `l`, in the order they must be sent: control:outdoor
// first, because switching it reloads the current limits from the stored set.
std::vector<std::pair<std::string, std::string>> config_entries(const DroneLimits& l);

// The firmware's configuration as the emulator keeps it: every key a client set, the
// factory values of the limits, and the indoor/outdoor sets behind the current limits.
class FirmwareSettings {
 public:
  FirmwareSettings();
  // Applies key = value as the firmware does; returns a sentence naming what was wrong when
  // a limit is not a number or outside its range (then nothing changes).
  std::optional<std::string> set(const std::string& key, const std::string& value);
  std::optional<std::string> get(const std::string& key) const;
  DroneLimits limits() const;

 private:
  std::map<std::string, std::string> values_;
};

}  // namespace dronecine::hw
