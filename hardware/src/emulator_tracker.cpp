#include "dronecine_hw/emulator_tracker.hpp"

#include <Eigen/Geometry>
#include <stdexcept>

namespace dronecine::hw {

EmulatorTrackerSource::EmulatorTrackerSource(std::vector<const ArDroneEmulator*> emulators, uint32_t first_id)
    : TrackerSource(LatencyConfig{}), emulators_(std::move(emulators)), first_id_(first_id) {
  for (const auto* e : emulators_)
    if (!e) throw std::invalid_argument("EmulatorTrackerSource: null emulator");
}

void EmulatorTrackerSource::poll(double now) {
  for (std::size_t i = 0; i < emulators_.size(); ++i) {
    const AirframeState s = emulators_[i]->truth();
    const Eigen::Quaterniond q(Eigen::AngleAxisd(s.yaw, Eigen::Vector3d::UnitZ()));
    const TrackerError e =
        store_.offer({BodyKind::Drone, first_id_ + static_cast<uint32_t>(i)}, now, s.position, q, s.velocity);
    if (e != TrackerError::OutOfOrder) stats_.count(e);
  }
}

}  // namespace dronecine::hw
