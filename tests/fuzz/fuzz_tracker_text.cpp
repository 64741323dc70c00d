// Recorded tracks: the tracker's CSV and BVH readers (hardware/src/tracker.cpp, bvh.cpp) and
// the BVH clip reader the host's scripted actors use (hw::BvhClip). The first byte picks the reader.
// Invariants: a rejection is a std::exception with a message; an accepted track is finite.
#include <stdexcept>

#include "dronecine_hw/tracker.hpp"
#include "harness.hpp"
#include "sim/bvh.hpp"

namespace hw = dronecine::hw;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const int which = data[0] % 3;
  const std::string path = fuzz::write_scratch(data + 1, size - 1, which == 0 ? ".csv" : ".bvh");
  try {
    if (which == 0) {
      for (const auto& [key, track] : hw::load_csv_tracks(path))
        for (const auto& s : track) FUZZ_CHECK(s.position.allFinite(), "accepted a non-finite CSV sample");
    } else if (which == 1) {
      for (const auto& s : hw::load_bvh_track(path, "Hips", 1.0)) FUZZ_CHECK(s.position.allFinite(), "non-finite BVH sample");
    } else {
      const auto clip = dronecine::sim::BvhClip::load(path, 1.0);
      FUZZ_CHECK(clip.duration() >= 0, "negative clip duration");
      for (double t : {0.0, 0.5 * clip.duration(), 1e9})
        (void)clip.sample(0, t, true);
    }
  } catch (const std::exception& e) {
    FUZZ_CHECK(e.what()[0] != '\0', "a rejection without a message");
  }
  return 0;
}
