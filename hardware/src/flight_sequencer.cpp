#include "dronecine_hw/flight_sequencer.hpp"

#include <sstream>
#include <stdexcept>

namespace dronecine::hw {

const char* to_string(FlightPhase p) {
  switch (p) {
    case FlightPhase::Idle: return "idle";
    case FlightPhase::Connecting: return "connecting";
    case FlightPhase::Trimming: return "trimming";
    case FlightPhase::TakingOff: return "taking-off";
    case FlightPhase::Flying: return "flying";
    case FlightPhase::Landing: return "landing";
    case FlightPhase::Done: return "done";
    case FlightPhase::Aborted: return "aborted";
  }
  return "unknown";
}

FlightSequencer::FlightSequencer(std::vector<ArDroneLink*> links, SafetySupervisor& safety,
                                 const TrackerSource& drone_tracker, SequencerConfig config)
    : links_(std::move(links)), safety_(safety), tracker_(drone_tracker), config_(config) {
  if (links_.empty()) throw std::invalid_argument("FlightSequencer: no drones");
  for (auto* l : links_)
    if (!l) throw std::invalid_argument("FlightSequencer: null link");
  for (double v : {config.connect_timeout, config.trim_settle, config.takeoff_timeout, config.fly_duration, config.land_timeout})
    if (!(v > 0)) throw std::invalid_argument("SequencerConfig: durations must be positive, got " + std::to_string(v));
  decisions_.resize(links_.size());
  commands_.resize(links_.size());
}

void FlightSequencer::enter(FlightPhase p, double now) {
  phase_ = p;
  phase_since_ = now;
}

void FlightSequencer::abort(const std::string& why, double now) {
  if (error_.empty()) error_ = why;
  land_all();
  bool up = false;
  for (auto* l : links_) up = up || l->airborne() || l->state() == LinkState::Landing;
  // Aborted only once nothing is in the air; until then the Landing phase carries on.
  enter(up ? FlightPhase::Landing : FlightPhase::Aborted, now);
}

void FlightSequencer::start(double now) {
  now_ = now;
  for (auto* l : links_) l->connect(now);
  enter(FlightPhase::Connecting, now);
}

void FlightSequencer::panic(const std::string& why) {
  safety_.panic(why);
  if (error_.empty()) error_ = "panic: " + why;
  if (phase_ == FlightPhase::Connecting || phase_ == FlightPhase::Trimming || phase_ == FlightPhase::Idle) {
    enter(FlightPhase::Aborted, now_);
    return;
  }
  if (!finished()) {
    land_all();
    enter(FlightPhase::Landing, now_);
  }
}

bool FlightSequencer::all(LinkState s) const {
  for (auto* l : links_)
    if (l->state() != s) return false;
  return true;
}

bool FlightSequencer::any_failed() const {
  for (auto* l : links_)
    if (l->state() == LinkState::Failed || l->state() == LinkState::Emergency) return true;
  return false;
}

void FlightSequencer::land_all() {
  for (auto* l : links_) l->land();
}

std::vector<DroneView> FlightSequencer::views(double now) const {
  std::vector<DroneView> v;
  for (std::size_t i = 0; i < links_.size(); ++i)
    v.push_back({static_cast<int>(i), links_[i], tracker_.body({BodyKind::Drone, static_cast<uint32_t>(i)}, now), now});
  return v;
}

void FlightSequencer::tick(double now) {
  now_ = now;
  for (auto* l : links_) l->tick(now);
  switch (phase_) {
    case FlightPhase::Connecting: step_connecting(now); break;
    case FlightPhase::Trimming:
      if (now - phase_since_ >= config_.trim_settle) {
        for (auto* l : links_) l->takeoff();
        enter(FlightPhase::TakingOff, now);
      }
      break;
    case FlightPhase::TakingOff: step_takeoff(now); break;
    case FlightPhase::Flying: step_flying(now); break;
    case FlightPhase::Landing: step_landing(now); break;
    default: break;
  }
}

void FlightSequencer::step_connecting(double now) {
  for (std::size_t i = 0; i < links_.size(); ++i)
    if (links_[i]->state() == LinkState::Failed)
      return abort("drone " + std::to_string(i) + ": " + links_[i]->last_error(), now);
  if (all(LinkState::Landed)) {
    for (auto* l : links_) l->trim();
    enter(FlightPhase::Trimming, now);
  } else if (now - phase_since_ > config_.connect_timeout) {
    abort("not every drone connected within " + std::to_string(config_.connect_timeout) + " s", now);
  }
}

// Safety judges every airborne drone; landing decisions reach the link at once.
void FlightSequencer::supervise(double now) {
  const auto v = views(now);
  for (std::size_t i = 0; i < links_.size(); ++i) {
    // A drone its link is landing because navdata stopped is still judged, so the link loss
    // is a safety event like any other (the land is already on its way).
    const bool lost_landing = links_[i]->link_lost() && links_[i]->state() == LinkState::Landing;
    if (!links_[i]->airborne() && !lost_landing) continue;
    DroneObservation obs;
    obs.link_ok = !links_[i]->link_lost();
    obs.last_pose_time = tracker_.last_measured({BodyKind::Drone, static_cast<uint32_t>(i)});
    if (v[i].pose) {
      obs.position = v[i].pose->position;
      obs.velocity = v[i].pose->velocity;
    }
    SafetyDecision d = safety_.check(static_cast<int>(i), obs, now);
    if (d.reason == SafetyReason::LinkLost && !links_[i]->last_error().empty()) d.message += " (" + links_[i]->last_error() + ")";
    if (d.action != SafetyAction::Pass && (decisions_[i].reason != d.reason || decisions_[i].action != d.action)) {
      std::ostringstream line;
      line.precision(3);
      line << std::fixed << now << " drone " << i << " " << to_string(d.action) << " " << to_string(d.reason) << ": "
           << d.message;
      events_.push_back(line.str());
    }
    decisions_[i] = d;
  }
}

bool FlightSequencer::settled(double now) const {
  for (const auto& v : views(now))
    if (!v.pose || v.pose->velocity.norm() > config_.settle_speed) return false;
  return true;
}

void FlightSequencer::step_takeoff(double now) {
  supervise(now);
  for (std::size_t i = 0; i < links_.size(); ++i) {
    if (decisions_[i].action == SafetyAction::Land) links_[i]->land();
    if (!links_[i]->airborne())
      return abort("drone " + std::to_string(i) + " did not take off (" + to_string(links_[i]->state()) +
                       "): " + links_[i]->last_error(),
                   now);
  }
  if (all(LinkState::Flying) && (settled(now) || now - phase_since_ > config_.takeoff_timeout / 2)) enter(FlightPhase::Flying, now);
  else if (now - phase_since_ > config_.takeoff_timeout)
    abort("not every drone took off within " + std::to_string(config_.takeoff_timeout) + " s", now);
}

void FlightSequencer::step_flying(double now) {
  supervise(now);
  std::vector<std::optional<Motion>> wanted(links_.size());
  if (director_) {
    wanted = director_(now - phase_since_, views(now));
    wanted.resize(links_.size());
  }
  bool any_up = false;
  for (std::size_t i = 0; i < links_.size(); ++i) {
    commands_[i] = decisions_[i].action == SafetyAction::Pass ? wanted[i] : std::nullopt;
    if (decisions_[i].action == SafetyAction::Pass && !wanted[i]) links_[i]->hover();
    else SafetySupervisor::apply(decisions_[i], *links_[i], wanted[i].value_or(Motion{}));
    any_up = any_up || links_[i]->airborne();
  }
  if (!any_up) abort("every drone left the air before the flight ended: " + why_down(), now);
  else if (now - phase_since_ >= config_.fly_duration) {
    land_all();
    enter(FlightPhase::Landing, now);
  }
}

std::string FlightSequencer::why_down() const {
  std::string out;
  for (std::size_t i = 0; i < links_.size(); ++i) {
    if (links_[i]->airborne()) continue;
    if (!out.empty()) out += "; ";
    out += "drone " + std::to_string(i) + " " + to_string(links_[i]->state());
    if (!links_[i]->last_error().empty()) out += ": " + links_[i]->last_error();
  }
  return out;
}

void FlightSequencer::step_landing(double now) {
  land_all();
  bool down = true;
  for (auto* l : links_)
    down = down && (l->state() == LinkState::Landed || l->state() == LinkState::Emergency || l->state() == LinkState::Failed);
  if (down) enter(error_.empty() && !any_failed() ? FlightPhase::Done : FlightPhase::Aborted, now);
  else if (now - phase_since_ > config_.land_timeout) {
    if (error_.empty()) error_ = "drones still airborne " + std::to_string(config_.land_timeout) + " s after land";
    enter(FlightPhase::Aborted, now);
  }
}

}  // namespace dronecine::hw
