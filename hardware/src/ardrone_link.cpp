#include "dronecine_hw/ardrone_link.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dronecine::hw {

namespace {

void require_positive(double v, const char* name) {
  if (!std::isfinite(v) || v <= 0)
    throw std::invalid_argument(std::string("LinkConfig.") + name + " must be a positive number of seconds, got " +
                                std::to_string(v));
}

LinkConfig validated(LinkConfig c) {
  parse_ipv4(c.drone_ip);
  parse_ipv4(c.local_ip);
  require_positive(c.send_interval, "send_interval");
  require_positive(c.keepalive_max, "keepalive_max");
  require_positive(c.trigger_resend_after, "trigger_resend_after");
  require_positive(c.link_loss_after, "link_loss_after");
  require_positive(c.config_retry, "config_retry");
  require_positive(c.config_timeout, "config_timeout");
  require_positive(c.connect_timeout, "connect_timeout");
  require_positive(c.takeoff_timeout, "takeoff_timeout");
  require_positive(c.emergency_ack_timeout, "emergency_ack_timeout");
  if (c.limits) {
    try {
      validate(*c.limits);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("LinkConfig.limits: ") + e.what());
    }
  }
  if (c.max_datagrams_per_tick < 1)
    throw std::invalid_argument("LinkConfig.max_datagrams_per_tick must be >= 1, got " +
                                std::to_string(c.max_datagrams_per_tick));
  return c;
}

constexpr double kMilliDegToRad = M_PI / 180000.0;
// Timing comparisons allow this much slack so a 20 ms interval stepped in 10 ms fake-clock
// ticks is not missed by rounding.
constexpr double kTimeSlack = 1e-9;

bool after_config(LinkState s) {
  return s != LinkState::Idle && s != LinkState::Connecting && s != LinkState::Failed;
}

}  // namespace

SendGapSummary summarise_gaps(std::vector<double> gaps) {
  SendGapSummary out;
  if (gaps.empty()) return out;
  out.count = static_cast<int>(gaps.size());
  double sum = 0, sq = 0;
  for (double g : gaps) {
    sum += g;
    sq += g * g;
    if (g > 0.03 + kTimeSlack) ++out.over_30ms;
  }
  out.mean = sum / out.count;
  out.stddev = std::sqrt(std::max(0.0, sq / out.count - out.mean * out.mean));
  std::sort(gaps.begin(), gaps.end());
  auto rank = [&](double q) { return gaps[std::min(gaps.size() - 1, static_cast<std::size_t>(q * (gaps.size() - 1) + 0.5))]; };
  out.p50 = rank(0.5);
  out.p99 = rank(0.99);
  out.max = gaps.back();
  return out;
}

const char* to_string(LinkState s) {
  switch (s) {
    case LinkState::Idle: return "idle";
    case LinkState::Connecting: return "connecting";
    case LinkState::Configuring: return "configuring";
    case LinkState::Landed: return "landed";
    case LinkState::TakingOff: return "taking-off";
    case LinkState::Flying: return "flying";
    case LinkState::Landing: return "landing";
    case LinkState::Emergency: return "emergency";
    case LinkState::Failed: return "failed";
  }
  return "unknown";
}

ArDroneLink::ArDroneLink(LinkConfig config)
    : config_(validated(std::move(config))),
      socket_(Endpoint{config_.local_ip, config_.local_port}),
      at_to_{config_.drone_ip, config_.at_port},
      nav_to_{config_.drone_ip, config_.navdata_port},
      queue_(at::kMaxDatagramBytes) {}

void ArDroneLink::set_state(LinkState s, double now) {
  state_ = s;
  state_since_ = now;
}

void ArDroneLink::fail(const std::string& why, double now) {
  last_error_ = why;
  set_state(LinkState::Failed, now);
}

void ArDroneLink::connect(double now) {
  now_ = now;
  if (state_ != LinkState::Idle && state_ != LinkState::Failed) return;
  last_sequence_.reset();
  telemetry_ = Telemetry{};
  link_lost_ = false;
  configured_.reset();
  set_state(LinkState::Connecting, now);
  send_trigger(now);
}

// The SDK's trigger: any datagram to 5554 makes the drone stream navdata back to its sender.
void ArDroneLink::send_trigger(double now) {
  static constexpr uint8_t kTrigger[4] = {1, 0, 0, 0};
  socket_.send_to(nav_to_, kTrigger, sizeof kTrigger);
  ++stats_.triggers_sent;
  last_trigger_ = now;
}

bool ArDroneLink::trim() {
  if (state_ != LinkState::Landed) {
    last_error_ = std::string("trim needs the drone landed and connected; link is ") + to_string(state_);
    return false;
  }
  queue_.add([](uint32_t s) { return at::ftrim(s); });
  trimmed_ = true;
  return true;
}

bool ArDroneLink::takeoff() {
  if (airborne()) return true;
  std::string why;
  if (state_ != LinkState::Landed) why = std::string("link is ") + to_string(state_) + ", not landed";
  else if (!trimmed_) why = "flat trim first (trim())";
  else if (link_lost_) why = "link lost";
  else if (telemetry_.state_bits & navdata::kEmergency) why = "drone reports emergency";
  if (!why.empty()) {
    last_error_ = "takeoff refused: " + why;
    return false;
  }
  pcmd_ = {};
  set_state(LinkState::TakingOff, now_);
  return true;
}

bool ArDroneLink::land() {
  pcmd_ = {};
  if (airborne()) set_state(LinkState::Landing, now_);
  if (state_ == LinkState::Landing || state_ == LinkState::Landed) return true;
  last_error_ = std::string("land: link is ") + to_string(state_);
  return false;
}

void ArDroneLink::emergency() {
  if (state_ == LinkState::Idle || state_ == LinkState::Emergency) return;
  pcmd_ = {};
  // The emergency bit toggles: sending it to a drone already in emergency would re-arm it.
  emergency_seen_ = (telemetry_.state_bits & navdata::kEmergency) != 0;
  set_state(LinkState::Emergency, now_);
}

void ArDroneLink::hover() { pcmd_ = {}; }

void ArDroneLink::move(const Motion& m) {
  if (!std::isfinite(m.roll) || !std::isfinite(m.pitch) || !std::isfinite(m.gaz) || !std::isfinite(m.yaw)) {
    last_error_ = "move: non-finite motion (roll " + std::to_string(m.roll) + ", pitch " + std::to_string(m.pitch) +
                  ", gaz " + std::to_string(m.gaz) + ", yaw " + std::to_string(m.yaw) + "); hovering";
    pcmd_ = {};
    return;
  }
  auto unit = [](double v) { return static_cast<float>(std::clamp(v, -1.0, 1.0)); };
  pcmd_ = at::Pcmd{true, unit(m.roll), unit(m.pitch), unit(m.gaz), unit(m.yaw)};
}

void ArDroneLink::tick(double now) {
  now_ = now;
  if (state_ == LinkState::Idle) return;
  receive_navdata(now);
  check_silence(now);
  check_timeouts(now);
  if (!after_config(state_)) return;
  const bool due = last_send_ < 0 || now - last_send_ + kTimeSlack >= config_.send_interval;
  if (due || !queue_.empty()) {
    queue_periodic();
    flush(now);
  }
}

void ArDroneLink::receive_navdata(double now) {
  for (int i = 0; i < config_.max_datagrams_per_tick; ++i) {
    auto d = socket_.receive();
    if (!d) return;
    auto r = navdata::parse(d->bytes);
    if (!r.ok() || d->from.host != config_.drone_ip) {
      ++stats_.navdata_corrupt;
      continue;
    }
    accept(r.packet, now);
  }
}

void ArDroneLink::accept(const navdata::Packet& p, double now) {
  if (last_sequence_ && p.sequence <= *last_sequence_) {
    ++stats_.navdata_out_of_order;
    return;
  }
  last_sequence_ = p.sequence;
  ++stats_.navdata_ok;
  link_lost_ = false;
  telemetry_.valid = true;
  telemetry_.received_at = now;
  telemetry_.state_bits = p.state;
  telemetry_.sequence = p.sequence;
  if (p.demo) {
    const auto& d = *p.demo;
    telemetry_.control = d.major();
    telemetry_.battery_percent = d.battery_percent;
    telemetry_.altitude_m = d.altitude_mm * 1e-3;
    telemetry_.pitch = d.theta_mdeg * kMilliDegToRad;
    telemetry_.roll = d.phi_mdeg * kMilliDegToRad;
    telemetry_.yaw = d.psi_mdeg * kMilliDegToRad;
    telemetry_.vx = d.vx_mm_s * 1e-3;
    telemetry_.vy = d.vy_mm_s * 1e-3;
    telemetry_.vz = d.vz_mm_s * 1e-3;
  }
  if (p.state & navdata::kComWatchdog) {
    queue_.add([](uint32_t s) { return at::comwdg(s); });
    ++stats_.watchdog_resets;
  }
  advance_state(p, now);
}

void ArDroneLink::advance_state(const navdata::Packet& p, double now) {
  const bool flying_bit = (p.state & navdata::kFlying) != 0;
  const auto major = p.demo ? p.demo->major() : navdata::ControlState::Default;
  if (p.state & navdata::kEmergency) {
    emergency_seen_ = true;
    if (after_config(state_) && state_ != LinkState::Emergency) {
      last_error_ = "drone reports emergency (state bits " + std::to_string(p.state) + ")";
      pcmd_ = {};
      set_state(LinkState::Emergency, now);
    }
  }
  switch (state_) {
    case LinkState::Connecting:
      config_entries_ = {{"general:navdata_demo", "TRUE"}};
      if (config_.limits)
        for (auto& e : config_entries(*config_.limits)) config_entries_.push_back(std::move(e));
      config_index_ = 0;
      config_step_ = ConfigStep::Clearing;
      set_state(LinkState::Configuring, now);
      configure(p, now);
      break;
    case LinkState::Configuring:
      configure(p, now);
      break;
    case LinkState::TakingOff:
      if (p.demo ? (major == navdata::ControlState::Flying || major == navdata::ControlState::Hovering) : flying_bit)
        set_state(LinkState::Flying, now);
      break;
    case LinkState::Landing:
    case LinkState::Flying:
      if (p.demo ? major == navdata::ControlState::Landed && !flying_bit : !flying_bit) {
        if (state_ == LinkState::Flying) last_error_ = "drone landed by itself";
        pcmd_ = {};
        set_state(LinkState::Landed, now);
      }
      break;
    default:
      break;
  }
}

void ArDroneLink::send_config_entry(double now) {
  const auto& [key, value] = config_entries_[config_index_];
  queue_.add([this](uint32_t s) { return at::config_ids(s, config_.session_id, config_.user_id, config_.app_id); });
  queue_.add([k = key, v = value](uint32_t s) { return at::config(s, k, v); });
  last_config_ = now;
}

void ArDroneLink::send_ack(double now) {
  queue_.add([](uint32_t s) { return at::ctrl(s, at::kCtrlAckMode, 0); });
  last_ack_sent_ = now;
}

// One navdata packet's worth of the handshake. A bit still set from an earlier client is
// cleared first, so the ack that follows a CONFIG is known to be for it.
void ArDroneLink::configure(const navdata::Packet& p, double now) {
  const bool ack = (p.state & navdata::kCommandAck) != 0;
  const bool retry_due = now - std::max(last_config_, last_ack_sent_) + kTimeSlack >= config_.config_retry;
  switch (config_step_) {
    case ConfigStep::Clearing:
      if (ack) {
        if (last_ack_sent_ < state_since_ || retry_due) send_ack(now);
        return;
      }
      config_since_ = now;
      send_config_entry(now);
      config_step_ = ConfigStep::WaitAck;
      return;
    case ConfigStep::WaitAck:
      if (ack) {
        send_ack(now);
        config_step_ = ConfigStep::WaitClear;
      } else if (retry_due) {
        send_config_entry(now);
      }
      return;
    case ConfigStep::WaitClear:
      if (ack) {
        if (retry_due) send_ack(now);
        return;
      }
      if (config_index_ + 1 < config_entries_.size()) {
        ++config_index_;
        config_since_ = now;
        send_config_entry(now);
        config_step_ = ConfigStep::WaitAck;
        return;
      }
      if (!p.demo) return;  // navdata_demo acknowledged; the demo stream is about to start
      configured_ = config_.limits;
      set_state(p.demo->major() == navdata::ControlState::Flying || p.demo->major() == navdata::ControlState::Hovering
                    ? LinkState::Flying
                    : LinkState::Landed,
                now);
      return;
  }
}

void ArDroneLink::check_silence(double now) {
  if (state_ == LinkState::Failed) return;
  const double since = telemetry_.valid ? telemetry_.received_at : state_since_;
  const double silence = now - since;
  if (silence + kTimeSlack >= config_.trigger_resend_after &&
      now - last_trigger_ + kTimeSlack >= config_.trigger_resend_after)
    send_trigger(now);
  if (!after_config(state_) || link_lost_ || silence + kTimeSlack < config_.link_loss_after) return;
  link_lost_ = true;
  ++stats_.link_losses;
  // A rebooted drone restarts its sequence at 1; without this reset we would drop it forever.
  last_sequence_.reset();
  if (airborne()) {
    last_error_ = "no navdata for " + std::to_string(silence) + " s: link lost, landing";
    pcmd_ = {};
    set_state(LinkState::Landing, now);
  }
}

void ArDroneLink::check_timeouts(double now) {
  const double in_state = now - state_since_;
  if (state_ == LinkState::Connecting && in_state > config_.connect_timeout) {
    fail("no navdata from " + nav_to_.str() + " within " + std::to_string(config_.connect_timeout) + " s", now);
    return;
  }
  if (state_ == LinkState::Configuring && config_step_ != ConfigStep::Clearing &&
      now - config_since_ > config_.config_timeout) {
    const auto& [key, value] = config_entries_[config_index_];
    fail("AT*CONFIG " + key + " = \"" + value + "\" not acknowledged by " + at_to_.str() + " within " +
             std::to_string(config_.config_timeout) + " s" +
             (config_step_ == ConfigStep::WaitClear ? " (its ack bit did not clear after AT*CTRL=5,0)" : ""),
         now);
    return;
  }
  if (state_ == LinkState::Configuring && config_step_ == ConfigStep::Clearing && in_state > config_.connect_timeout) {
    fail("the drone at " + at_to_.str() + " kept its command-ack bit set through AT*CTRL=5,0 for " +
             std::to_string(config_.connect_timeout) + " s",
         now);
    return;
  }
  if (state_ == LinkState::TakingOff && in_state > config_.takeoff_timeout) {
    last_error_ = "take-off not confirmed by navdata within " + std::to_string(config_.takeoff_timeout) + " s; landing";
    set_state(LinkState::Landing, now);
  }
}

void ArDroneLink::queue_periodic() {
  at::RefAction ref = at::RefAction::Land;
  if (airborne()) ref = at::RefAction::Takeoff;
  if (state_ == LinkState::Emergency && !emergency_seen_ && now_ - state_since_ < config_.emergency_ack_timeout)
    ref = at::RefAction::Emergency;
  queue_.add([ref](uint32_t s) { return at::ref(s, ref); });
  const at::Pcmd p = state_ == LinkState::Flying ? pcmd_ : at::Pcmd{};
  queue_.add([p](uint32_t s) { return at::pcmd(s, p); });
}

void ArDroneLink::flush(double now) {
  const auto count = static_cast<int>(queue_.pending());
  if (count == 0) return;
  for (const auto& dgram : queue_.take_datagrams()) {
    socket_.send_to(at_to_, dgram);
    ++stats_.datagrams_sent;
  }
  stats_.commands_sent += count;
  if (last_send_ >= 0) {
    const double gap = now - last_send_;
    if (gap > config_.keepalive_max + kTimeSlack) ++stats_.late_sends;
    stats_.max_send_gap = std::max(stats_.max_send_gap, gap);
    if (send_gaps_.size() < kMaxGapsKept) send_gaps_.push_back(gap);
  }
  last_send_ = now;
}

}  // namespace dronecine::hw
