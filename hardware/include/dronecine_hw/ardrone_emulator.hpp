#pragma once
// A UDP AR.Drone 2.0: reads AT commands on its AT port, streams navdata from its navdata port
// to whoever sent the last datagram there, and flies an Airframe. tick(now)-driven, no threads.
// Several run at once on distinct 127.0.0.1 port pairs (real drones differ by IP instead).
//
// Firmware behaviour it reproduces (each rule and its source: docs/hardware.md, "Emulator"):
// sequence numbers 0..INT32_MAX, a lower one is ignored, a 1 or 2 s of silence resets the
// count; AT*REF reads only bits 8 and 9 (the guide's base bits may be missing) and takes off
// on a rising edge of bit 9 only; FTRIM with or without the trailing comma; navdata is
// bootstrap (header only) until AT*CONFIG general:navdata_demo TRUE; every accepted
// AT*CONFIG sets the ack bit until AT*CTRL=<seq>,5,0, and the control: limits are applied to
// the airframe; the COM watchdog bit is set after `watchdog_after` without commands and
// cleared only by AT*COMWDG, and the drone hovers while commands are stale, but a fresh
// PCMD is obeyed whatever the bit; after `com_lost_after` without commands an airborne
// drone lands; the REF emergency bit toggles emergency on its rising edge.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dronecine_hw/airframe.hpp"
#include "dronecine_hw/at_commands.hpp"
#include "dronecine_hw/drone_config.hpp"
#include "dronecine_hw/navdata.hpp"
#include "dronecine_hw/udp_socket.hpp"

namespace dronecine::hw {

struct EmulatorConfig {
  std::string bind_ip = "127.0.0.1";
  uint16_t at_port = 0;        // 0: any free port (read it back with at_port())
  uint16_t navdata_port = 0;
  double navdata_period = 1.0 / 15;  // navdata_demo streams at 15 Hz on the real drone
  double watchdog_after = 0.25;
  double com_lost_after = 2.0;
  double takeoff_altitude = 1.0;     // m; the firmware climbs to about 1 m and hovers
  double landing_gaz = 0.7;          // fraction of max vertical speed used to descend
  double battery_drain_per_s = 0.05; // percent per second in flight (about 12 min)
  // On the floor: its z is the ground the built-in airframe lands on and the zero of the
  // navdata altitude (the drone's ultrasound measures height above ground).
  Eigen::Vector3d start_position = Eigen::Vector3d::Zero();
  double start_yaw = 0;
  int max_datagrams_per_tick = 64;
  std::size_t max_log = 100000;  // received commands kept for inspection
};

struct ReceivedCommand {
  double time = 0;
  at::Parsed command;
  bool accepted = false;  // false: sequence number not above the last one
};

struct EmulatorStats {
  int at_datagrams = 0;
  int commands = 0;
  int malformed = 0;
  int out_of_sequence = 0;
  int oversized_datagrams = 0;  // above 1024 bytes: the firmware drops them
  int triggers = 0;
  int navdata_sent = 0;
  int config_commands = 0;
  int ctrl_acks = 0;
  int watchdog_resets = 0;
  int watchdog_trips = 0;
  int config_rejected = 0;    // a control: limit that was not a number or out of range (not acked)
  int pcmd_clamped = 0;       // PCMD values outside [-1, 1], clamped
  int takeoffs_held = 0;      // REF with bit 9 while landed, without the rising edge take-off needs
  int sequence_resets = 0;    // the count restarted (a 1, or after com_lost_after of silence)
};

class ArDroneEmulator {
 public:
  explicit ArDroneEmulator(EmulatorConfig config = {}, std::unique_ptr<Airframe> airframe = nullptr);

  void tick(double now);

  uint16_t at_port() const { return at_socket_.local_port(); }
  uint16_t navdata_port() const { return nav_socket_.local_port(); }
  navdata::ControlState control_state() const { return control_; }
  uint32_t state_bits() const;
  bool demo_mode() const { return demo_mode_; }
  bool emergency() const { return emergency_; }
  bool trimmed() const { return trims_ > 0; }
  const FirmwareSettings& settings() const { return settings_; }
  AirframeLimits airframe_limits() const { return airframe_->limits(); }
  // The sentence of the last AT*CONFIG refused (empty if none was).
  const std::string& last_config_error() const { return last_config_error_; }
  AirframeState truth() const { return airframe_->state(); }
  const std::vector<ReceivedCommand>& log() const { return log_; }
  // Every navdata packet sent, oldest first (the first max_log), to check what a client parsed.
  const std::vector<navdata::Packet>& sent() const { return sent_; }
  const EmulatorStats& stats() const { return stats_; }
  // Test hook: stop answering (navdata and command handling), as a drone out of Wi-Fi range.
  void set_radio_silent(bool silent) { radio_silent_ = silent; }

 private:
  void receive_commands(double now);
  void receive_triggers();
  void handle(const at::Parsed& c, double now);
  bool sequence_ok(uint32_t seq) const;
  void handle_ref(int32_t value);
  void handle_config(const at::Parsed& c);
  void update_flight(double now, double dt);
  AirframeCommand airframe_command() const;
  void send_navdata(double now);

  EmulatorConfig config_;
  std::unique_ptr<Airframe> airframe_;
  UdpSocket at_socket_, nav_socket_;
  std::optional<Endpoint> client_;
  navdata::ControlState control_ = navdata::ControlState::Landed;
  bool demo_mode_ = false, ack_pending_ = false, watchdog_ = false, com_lost_ = false;
  bool emergency_ = false, emergency_bit_ = false, radio_silent_ = false;
  bool takeoff_bit_ = false;  // bit 9 of the last REF
  bool stale_ = false;        // no command for watchdog_after: the drone hovers
  FirmwareSettings settings_;
  std::string last_config_error_;
  int trims_ = 0;
  at::Pcmd pcmd_;
  std::optional<uint32_t> last_seq_;
  double last_command_ = 0, last_navdata_ = -1, last_tick_ = -1;
  uint32_t nav_sequence_ = 0;
  double battery_ = 100;
  std::vector<ReceivedCommand> log_;
  std::vector<navdata::Packet> sent_;
  EmulatorStats stats_;
};

}  // namespace dronecine::hw
