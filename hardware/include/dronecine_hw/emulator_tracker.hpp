#pragma once
// Perfect tracking of emulated drones: each emulator's airframe truth becomes drone body i.
// This is what a dry run uses in place of motion capture.
#include <vector>

#include "dronecine_hw/ardrone_emulator.hpp"
#include "dronecine_hw/tracker.hpp"

namespace dronecine::hw {

class EmulatorTrackerSource final : public TrackerSource {
 public:
  // The emulators must outlive this source. Drone i is BodyKey{Drone, first_id + i}.
  explicit EmulatorTrackerSource(std::vector<const ArDroneEmulator*> emulators, uint32_t first_id = 0);
  void poll(double now) override;

 private:
  std::vector<const ArDroneEmulator*> emulators_;
  uint32_t first_id_;
};

}  // namespace dronecine::hw
