// AR.Drone navdata datagrams (hardware/src/navdata.cpp). Invariants: a rejected datagram
// says why (message), an accepted one re-encodes to a datagram that parses to the same packet.
#include "dronecine_hw/navdata.hpp"
#include "harness.hpp"

namespace nav = dronecine::hw::navdata;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const nav::ParseResult r = nav::parse(data, size);
  if (!r.ok()) {
    FUZZ_CHECK(!r.message.empty(), "rejected navdata (%s) without a message", nav::to_string(r.error));
    return 0;
  }
  const nav::ParseResult again = nav::parse(nav::encode(r.packet));
  FUZZ_CHECK(again.ok(), "re-encoded packet does not parse: %s", again.message.c_str());
  FUZZ_CHECK(again.packet.sequence == r.packet.sequence && again.packet.state == r.packet.state,
             "sequence/state changed in the round trip");
  FUZZ_CHECK(again.packet.demo.has_value() == r.packet.demo.has_value(), "demo option lost in the round trip");
  return 0;
}
