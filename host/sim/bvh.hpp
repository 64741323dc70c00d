#pragma once
// The host's scripted actors read BVH with the tracker's reader (hardware/), the only one.
#include "dronecine_hw/bvh.hpp"

namespace dronecine::sim {
using hw::BvhClip;
}  // namespace dronecine::sim
