#pragma once
// Conversions from C settings structs that more than one api/*.cpp file needs.
#include "control/tracking_controller.hpp"
#include "dronecine/dronecine.h"

namespace dronecine::api {

// Throws Error(InvalidArgument) for a has_gimbal other than 0/1; the controller's own
// validate() checks the values.
control::ControllerSettings to_controller_settings(const dc_controller_settings& s);

}  // namespace dronecine::api
