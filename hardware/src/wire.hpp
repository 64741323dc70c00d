#pragma once
// Little-endian wire values for navdata and the tracker stream. memcpy keeps them free of
// alignment and aliasing traps; the hosts we build for (x86-64, arm64) are little-endian,
// which the static_assert below keeps honest.
#include <bit>
#include <cstdint>
#include <cstring>
#include <vector>

namespace dronecine::hw::wire {

static_assert(std::endian::native == std::endian::little, "the AR.Drone and tracker wire formats are little-endian");

template <class T>
void put(std::vector<uint8_t>& out, T v) {
  const auto at = out.size();
  out.resize(at + sizeof v);
  std::memcpy(out.data() + at, &v, sizeof v);
}

template <class T>
T get(const uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

}  // namespace dronecine::hw::wire
