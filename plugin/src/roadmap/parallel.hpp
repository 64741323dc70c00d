#pragma once
// Deterministic data parallelism: [0, n) is split into contiguous blocks, one per worker, and
// each index writes only its own output slot, so results never depend on the thread count.
#include <algorithm>
#include <exception>
#include <thread>
#include <vector>

namespace dronecine::roadmap {

template <typename F>
void parallel_for(int64_t n, int threads, F&& body) {
  threads = static_cast<int>(std::max<int64_t>(1, std::min<int64_t>(threads, n)));
  if (threads == 1) {
    for (int64_t i = 0; i < n; ++i) body(i);
    return;
  }
  std::vector<std::exception_ptr> errors(threads);
  auto run = [&](int w) {
    const int64_t lo = n * w / threads, hi = n * (w + 1) / threads;
    try {
      for (int64_t i = lo; i < hi; ++i) body(i);
    } catch (...) {
      errors[w] = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  for (int w = 1; w < threads; ++w) pool.emplace_back(run, w);
  run(0);
  for (auto& t : pool) t.join();
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace dronecine::roadmap
