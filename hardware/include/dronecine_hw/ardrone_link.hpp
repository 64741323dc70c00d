#pragma once
// The host side of one AR.Drone 2.0: AT commands out on UDP 5556, navdata in from 5554.
// Driven entirely by tick(now) — no threads — so a FakeClock makes it deterministic.
//
//   Idle --connect--> Connecting --navdata--> Configuring --ack--> Landed
//   Landed --trim, takeoff--> TakingOff --flying--> Flying --land--> Landing --landed--> Landed
//   any --emergency()/drone emergency bit--> Emergency;  Connecting/Configuring --timeout--> Failed
// Link loss (navdata silent for link_loss_after) while airborne forces Landing.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "dronecine_hw/at_commands.hpp"
#include "dronecine_hw/command_queue.hpp"
#include "dronecine_hw/drone_config.hpp"
#include "dronecine_hw/navdata.hpp"
#include "dronecine_hw/udp_socket.hpp"

namespace dronecine::hw {

struct LinkConfig {
  std::string drone_ip = "192.168.1.1";  // the AR.Drone's own access point address
  uint16_t at_port = 5556;
  uint16_t navdata_port = 5554;
  std::string local_ip = "0.0.0.0";  // tests bind 127.0.0.1
  uint16_t local_port = 0;           // 0: any free port (the drone answers the trigger's source)
  // Least seconds between periodic AT datagrams. The guide asks for one at least every 30 ms;
  // 15 ms means a 50 Hz caller sends on every tick despite its jitter.
  double send_interval = 0.015;
  double keepalive_max = 0.03;          // a gap above this is counted in LinkStats::late_sends
  double trigger_resend_after = 0.25;   // navdata silence that makes us re-send the trigger
  double link_loss_after = 1.0;         // navdata silence that counts as link loss (lands)
  double config_retry = 0.5;            // re-send an AT*CONFIG (or CTRL ack) the drone did not answer
  double config_timeout = 2.0;          // one AT*CONFIG not acknowledged in this long -> Failed
  double connect_timeout = 5.0;         // Connecting longer than this -> Failed
  double takeoff_timeout = 6.0;         // the drone's own take-off takes about 3-5 s
  double emergency_ack_timeout = 1.0;
  int max_datagrams_per_tick = 64;      // bounds the receive loop
  std::string session_id = "00000000", user_id = "00000000", app_id = "00000000";
  // Sent after general:navdata_demo, each acknowledged before the next (nullopt: the drone
  // keeps whatever it was last set to). The controller's design model should be these values.
  std::optional<DroneLimits> limits;
};

enum class LinkState { Idle, Connecting, Configuring, Landed, TakingOff, Flying, Landing, Emergency, Failed };
const char* to_string(LinkState s);

// Fractions of the drone's configured maxima, SDK signs (see at::Pcmd).
struct Motion {
  double roll = 0, pitch = 0, gaz = 0, yaw = 0;
};

// The latest navdata in SI units.
struct Telemetry {
  bool valid = false;
  double received_at = 0;  // local clock
  uint32_t state_bits = 0;
  uint32_t sequence = 0;
  navdata::ControlState control = navdata::ControlState::Default;
  double battery_percent = 0;
  double altitude_m = 0;
  double roll = 0, pitch = 0, yaw = 0;  // radians
  double vx = 0, vy = 0, vz = 0;        // m/s, body frame (forward, right, up)
};

struct LinkStats {
  int navdata_ok = 0;
  int navdata_corrupt = 0;       // failed navdata::parse (bad magic, size, checksum, ...)
  int navdata_out_of_order = 0;  // sequence not above the last accepted one
  int datagrams_sent = 0;
  int commands_sent = 0;
  int triggers_sent = 0;
  int watchdog_resets = 0;  // AT*COMWDG sent because the drone's watchdog bit was set
  int late_sends = 0;       // AT gaps above keepalive_max (the caller ticked too slowly)
  int link_losses = 0;
  double max_send_gap = 0;  // s, the longest time between two AT datagrams
};

// The gaps between successive AT datagrams, for the send loop's jitter.
struct SendGapSummary {
  int count = 0;
  double mean = 0, stddev = 0, p50 = 0, p99 = 0, max = 0;  // s
  int over_30ms = 0;
};
SendGapSummary summarise_gaps(std::vector<double> gaps);

class ArDroneLink {
 public:
  explicit ArDroneLink(LinkConfig config);

  void connect(double now);
  // Each returns false and sets last_error() when not allowed in the current state.
  bool trim();
  bool takeoff();
  bool land();
  void emergency();
  void hover();
  // Non-finite values hover instead (and set last_error); values are clamped to [-1, 1].
  void move(const Motion& m);

  void tick(double now);

  LinkState state() const { return state_; }
  bool trimmed() const { return trimmed_; }
  bool airborne() const { return state_ == LinkState::TakingOff || state_ == LinkState::Flying; }
  bool link_lost() const { return link_lost_; }
  const Telemetry& telemetry() const { return telemetry_; }
  const LinkStats& stats() const { return stats_; }
  // Seconds between successive AT datagrams, oldest first (the first kMaxGapsKept).
  const std::vector<double>& send_gaps() const { return send_gaps_; }
  static constexpr std::size_t kMaxGapsKept = 1 << 20;
  const std::string& last_error() const { return last_error_; }
  const LinkConfig& config() const { return config_; }
  // The limits the drone acknowledged (nullopt until every one was, or if none were asked).
  const std::optional<DroneLimits>& configured_limits() const { return configured_; }
  uint16_t local_port() const { return socket_.local_port(); }

 private:
  void receive_navdata(double now);
  void accept(const navdata::Packet& p, double now);
  void advance_state(const navdata::Packet& p, double now);
  void configure(const navdata::Packet& p, double now);
  void send_config_entry(double now);
  void send_ack(double now);
  void check_silence(double now);
  void check_timeouts(double now);
  void queue_periodic();
  void flush(double now);
  void send_trigger(double now);
  void set_state(LinkState s, double now);
  void fail(const std::string& why, double now);

  LinkConfig config_;
  UdpSocket socket_;
  Endpoint at_to_, nav_to_;
  CommandQueue queue_;
  LinkState state_ = LinkState::Idle;
  double state_since_ = 0;
  double now_ = 0;
  double last_send_ = -1;
  double last_trigger_ = -1;
  double last_config_ = -1;
  // The AT*CONFIG handshake: every entry waits for the ack bit, answered by AT*CTRL=5,0,
  // and for the bit to clear before the next one goes.
  enum class ConfigStep { Clearing, WaitAck, WaitClear };
  std::vector<std::pair<std::string, std::string>> config_entries_;
  std::size_t config_index_ = 0;
  ConfigStep config_step_ = ConfigStep::Clearing;
  double config_since_ = 0;    // the current entry's first send
  double last_ack_sent_ = -1;
  std::optional<DroneLimits> configured_;
  bool trimmed_ = false;
  bool link_lost_ = false;
  bool emergency_seen_ = false;
  std::optional<uint32_t> last_sequence_;
  at::Pcmd pcmd_;
  Telemetry telemetry_;
  LinkStats stats_;
  std::vector<double> send_gaps_;
  std::string last_error_;
};

}  // namespace dronecine::hw
