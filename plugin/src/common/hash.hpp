#pragma once
// FNV-1a 64-bit: cheap, stable across runs and platforms of the same endianness; used as a
// cache key and for determinism checks, not for security.
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace dronecine::common {

class Fnv1a {
 public:
  void add_bytes(const void* data, size_t n) {
    auto* p = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < n; ++i) {
      h_ ^= p[i];
      h_ *= 1099511628211ull;
    }
  }
  template <typename T>
  void add(const T& v) { add_bytes(&v, sizeof(T)); }
  template <typename T>
  void add_span(const T* v, size_t n) { add_bytes(v, n * sizeof(T)); }
  void add_string(std::string_view s) { add_bytes(s.data(), s.size()); }
  uint64_t value() const { return h_; }

 private:
  uint64_t h_ = 1469598103934665603ull;
};

}  // namespace dronecine::common
