// The framing library file (plugin/src/framing/framing_library.cpp). Invariants: a rejection
// is Error(BadFormat) naming the library; an accepted library has unique names, 1 or 2
// targets and non-empty finite intervals.
#include <cmath>
#include <set>

#include "common/error.hpp"
#include "framing/framing_library.hpp"
#include "harness.hpp"

using namespace dronecine;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const framing::FramingLibrary lib = framing::parse_framing_library(text, "'fuzz'");
    FUZZ_CHECK(!lib.framings.empty(), "accepted an empty library");
    std::set<std::string> names;
    for (const auto& f : lib.framings) {
      FUZZ_CHECK(!f.name.empty() && names.insert(f.name).second, "empty or duplicate name '%s'", f.name.c_str());
      FUZZ_CHECK(f.target_count == 1 || f.target_count == 2, "target count %d", f.target_count);
      for (const auto& i : {f.alpha, f.phi, f.theta})
        FUZZ_CHECK(std::isfinite(i.lo) && std::isfinite(i.hi) && i.lo < i.hi, "bad interval [%g, %g]", i.lo, i.hi);
    }
  } catch (const Error& e) {
    FUZZ_CHECK(e.status() == Status::BadFormat, "status %d for a bad library", static_cast<int>(e.status()));
    FUZZ_CHECK(fuzz::contains(e.what(), "framing"), "message does not name the library: %s", e.what());
  }
  return 0;
}
