#pragma once
// dc_controller_step is stateless for the caller, but solving the Riccati equations every
// call would be wasteful: the controller for the last settings seen is kept.
#include <optional>

#include "control/tracking_controller.hpp"

namespace dronecine::control {

class ControllerCache {
 public:
  const TrackingController& get(const ControllerSettings& s) {
    if (!controller_ || !(controller_->settings() == s)) controller_.emplace(s);
    return *controller_;
  }

 private:
  std::optional<TrackingController> controller_;
};

}  // namespace dronecine::control
