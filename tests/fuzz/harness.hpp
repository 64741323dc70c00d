#pragma once
// Shared by every harness in tests/fuzz: the libFuzzer entry point is what each file
// defines; FUZZ_CHECK turns a broken invariant into a crash the fuzzer (or the replay
// runner in the normal build) reports with the sentence.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <unistd.h>

#define FUZZ_CHECK(cond, ...)                                                       \
  do {                                                                              \
    if (!(cond)) {                                                                  \
      std::fprintf(stderr, "invariant broken at %s:%d: %s\n", __FILE__, __LINE__, #cond); \
      std::fprintf(stderr, __VA_ARGS__);                                            \
      std::fprintf(stderr, "\n");                                                   \
      std::abort();                                                                 \
    }                                                                               \
  } while (0)

namespace fuzz {

// A per-process scratch file (the libraries under test read files, not memory).
inline std::string scratch_file(const std::string& ext) {
  static const std::string dir = [] {
    const auto d = std::filesystem::temp_directory_path() / ("dc_fuzz_" + std::to_string(getpid()));
    std::filesystem::create_directories(d);
    return d.string();
  }();
  return dir + "/input" + ext;
}

inline std::string write_scratch(const uint8_t* data, size_t size, const std::string& ext) {
  const std::string path = scratch_file(ext);
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

inline bool contains(std::string_view text, std::string_view word) { return text.find(word) != std::string_view::npos; }

}  // namespace fuzz

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);
