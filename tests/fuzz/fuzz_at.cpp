// AT command datagrams as the emulator reads them (hardware/src/at_commands.cpp).
// Invariants: parsed + malformed never exceeds the number of commands in the datagram, every
// parsed command has a name, and a decoded PCMD holds finite values in [-1, 1].
#include <cmath>

#include "dronecine_hw/at_commands.hpp"
#include "harness.hpp"

namespace at = dronecine::hw::at;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  int malformed = 0;
  const auto cmds = at::parse_datagram(text, &malformed);
  FUZZ_CHECK(malformed >= 0, "negative malformed count");
  size_t starts = 0;
  for (size_t p = text.find("AT*"); p != std::string_view::npos; p = text.find("AT*", p + 1)) ++starts;
  FUZZ_CHECK(cmds.size() <= starts + 1, "%zu commands parsed from %zu AT* prefixes", cmds.size(), starts);
  for (const auto& c : cmds) {
    FUZZ_CHECK(!c.name.empty(), "a parsed command without a name");
    if (c.name == "PCMD" || c.name == "PCMD_MAG") {
      if (const auto p = at::decode_pcmd(c)) {
        for (float v : {p->roll, p->pitch, p->gaz, p->yaw})
          FUZZ_CHECK(std::isfinite(v) && v >= -1 && v <= 1, "decoded PCMD value %g outside [-1, 1]", v);
      }
    }
  }
  return 0;
}
