// One motion-capture UDP datagram (hardware/src/tracker.cpp): records of 76 bytes. Invariants:
// an accepted record is finite with a unit quaternion and re-encodes to the same bytes' meaning.
#include <cmath>

#include "dronecine_hw/tracker.hpp"
#include "harness.hpp"

namespace hw = dronecine::hw;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  for (size_t at = 0; at + hw::kTrackerRecordSize <= size && at / hw::kTrackerRecordSize < hw::kTrackerMaxRecords;
       at += hw::kTrackerRecordSize) {
    hw::TrackerPacket p;
    const hw::TrackerError e = hw::decode_tracker_record(data + at, p);
    FUZZ_CHECK(hw::to_string(e) != nullptr, "unnamed tracker error");
    if (e != hw::TrackerError::None) continue;
    FUZZ_CHECK(p.position.allFinite() && std::isfinite(p.timestamp), "accepted a non-finite record");
    FUZZ_CHECK(std::abs(p.orientation.norm() - 1) < 1e-6, "accepted a non-unit quaternion (norm %g)", p.orientation.norm());
    const auto bytes = hw::encode_tracker_packet(p);
    hw::TrackerPacket q;
    FUZZ_CHECK(hw::decode_tracker_record(bytes.data(), q) == hw::TrackerError::None, "re-encoded record rejected");
    FUZZ_CHECK((q.position - p.position).norm() <= 1e-9 * (1 + p.position.norm()), "position changed in the round trip");
  }
  return 0;
}
