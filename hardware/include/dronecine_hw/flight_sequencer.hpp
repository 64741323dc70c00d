#pragma once
// The fleet's flight from the ground and back, tick-driven:
//   Connecting -> Trimming -> TakingOff -> Flying (the director commands, the safety
//   supervisor filters) -> Landing -> Done;  a failure or timeout on the way -> Aborted
//   (after landing whatever is airborne). Panic lands everything from any phase.
// The host's `fly` command runs it on the steady clock; tests run it on a FakeClock against
// emulators. It owns no sockets: the caller ticks emulators and polls trackers.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "dronecine_hw/ardrone_link.hpp"
#include "dronecine_hw/safety.hpp"
#include "dronecine_hw/tracker.hpp"

namespace dronecine::hw {

struct SequencerConfig {
  double connect_timeout = 6.0;  // s for every link to reach Landed (connected, configured)
  double trim_settle = 0.3;      // s between AT*FTRIM and take-off (the drone must be still)
  double takeoff_timeout = 10.0; // s for every drone to report flying
  double settle_speed = 0.1;     // m/s: Flying starts once every tracked drone is this still
  double fly_duration = 5.0;     // s in the Flying phase before landing
  double land_timeout = 15.0;    // s for every drone to touch down
};

enum class FlightPhase { Idle, Connecting, Trimming, TakingOff, Flying, Landing, Done, Aborted };
const char* to_string(FlightPhase p);

// What the director sees of one drone.
struct DroneView {
  int index = 0;
  const ArDroneLink* link = nullptr;
  std::optional<TrackedBody> pose;  // latency-compensated, nullopt if never tracked
  double now = 0;                   // local clock time of the view (for navdata's age)
};

// Returns one wanted motion per drone (nullopt = hover). t is seconds since Flying began.
using Director = std::function<std::vector<std::optional<Motion>>(double t, const std::vector<DroneView>& drones)>;

class FlightSequencer {
 public:
  // Drone i of `links` is tracked as BodyKey{Drone, i} in `drone_tracker`. All references
  // must outlive the sequencer.
  FlightSequencer(std::vector<ArDroneLink*> links, SafetySupervisor& safety, const TrackerSource& drone_tracker,
                  SequencerConfig config = {});

  void set_director(Director d) { director_ = std::move(d); }
  void start(double now);
  void tick(double now);
  void panic(const std::string& why);

  FlightPhase phase() const { return phase_; }
  bool finished() const { return phase_ == FlightPhase::Done || phase_ == FlightPhase::Aborted; }
  const std::string& error() const { return error_; }
  const std::vector<SafetyDecision>& decisions() const { return decisions_; }
  const std::vector<std::optional<Motion>>& commands() const { return commands_; }
  std::vector<DroneView> views(double now) const;
  // Every non-pass safety decision, as "t drone action reason: message" lines.
  const std::vector<std::string>& safety_events() const { return events_; }

 private:
  void enter(FlightPhase p, double now);
  void abort(const std::string& why, double now);
  void supervise(double now);
  void step_connecting(double now);
  void step_takeoff(double now);
  void step_flying(double now);
  void step_landing(double now);
  bool all(LinkState s) const;
  bool any_failed() const;
  void land_all();
  std::string why_down() const;
  bool settled(double now) const;  // every drone tracked and slower than settle_speed  // "drone i STATE: last error" for each drone not airborne

  std::vector<ArDroneLink*> links_;
  SafetySupervisor& safety_;
  const TrackerSource& tracker_;
  SequencerConfig config_;
  Director director_;
  FlightPhase phase_ = FlightPhase::Idle;
  double phase_since_ = 0, now_ = 0;
  std::string error_;
  std::vector<SafetyDecision> decisions_;
  std::vector<std::optional<Motion>> commands_;
  std::vector<std::string> events_;
};

}  // namespace dronecine::hw
