#pragma once
// How far from the origin the scene layer works. Vertices and caller coordinates beyond
// this are refused: Embree builds its BVH in float, whose spacing at 1e6 m is 6 cm (a drone
// radius is ~0.3 m), and much beyond it the rays Embree is given stop being valid at all
// (an assertion inside Embree, not an error).
namespace dronecine::scene {

constexpr double kMaxCoordinate = 1e6;  // metres (and m/s for velocities)

}  // namespace dronecine::scene
