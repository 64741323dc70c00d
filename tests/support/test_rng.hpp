#pragma once
// One seeded generator for the property tests, so every suite draws the same way.
#include <cstdint>
#include <random>

struct Rng {
  std::mt19937_64 g;
  explicit Rng(uint64_t s) : g(s) {}
  double uni(double a, double b) { return std::uniform_real_distribution<double>(a, b)(g); }
};
