// Sphere-to-sphere visibility (Oskam et al. 2009, section 4.2): the fraction of segments
// between random points of the two spheres that Embree finds unobstructed by static geometry.
// Dynamic obstacles are left out on purpose: they move, the table is built once.
#include <cmath>
#include <random>

#include "common/error.hpp"
#include "common/hash.hpp"
#include "roadmap/parallel.hpp"
#include "roadmap/roadmap.hpp"
#include "scene/scene.hpp"

namespace dronecine::roadmap {
namespace {

// Rows per progress report: small enough that cancelling stops within tens of milliseconds.
constexpr int kRowsPerChunk = 16;

// Uniform points in the ball, seeded per sphere so the table does not depend on thread order.
std::vector<Vec3> ball_points(const Sphere& s, int k, uint64_t seed, int32_t index) {
  common::Fnv1a h;
  h.add(seed);
  h.add(index);
  std::mt19937_64 rng(h.value());
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Vec3> pts;
  pts.reserve(k);
  while (static_cast<int>(pts.size()) < k) {
    const Vec3 v(u(rng), u(rng), u(rng));
    if (v.squaredNorm() <= 1.0) pts.push_back(s.centre + s.radius * v);
  }
  return pts;
}

}  // namespace

std::vector<uint8_t> sphere_visibility(const scene::Scene& scene, const std::vector<Sphere>& spheres,
                                       const BuildParams& params, const ProgressFn& progress) {
  check_params(params);
  const auto n = static_cast<int64_t>(spheres.size());
  const int k = params.visibility_rays;
  std::vector<std::vector<Vec3>> pts(n);
  parallel_for(n, params.threads, [&](int64_t i) { pts[i] = ball_points(spheres[i], k, params.seed, static_cast<int32_t>(i)); });
  std::vector<uint8_t> vis(static_cast<size_t>(n * n), 0);
  const double range = params.visibility_range;
  auto row = [&](int64_t i) {
    vis[i * n + i] = 255;
    for (int64_t j = i + 1; j < n; ++j) {
      const double gap = (spheres[i].centre - spheres[j].centre).norm() - spheres[i].radius - spheres[j].radius;
      int seen = 0;
      if (range <= 0 || gap <= range)
        for (int r = 0; r < k; ++r) seen += scene.segment_visible(pts[i][r], pts[j][r], false) ? 1 : 0;
      const auto v = static_cast<uint8_t>(std::lround(255.0 * seen / k));
      vis[i * n + j] = v;
      vis[j * n + i] = v;
    }
  };
  const double total_pairs = 0.5 * static_cast<double>(n) * static_cast<double>(n + 1);
  double done_pairs = 0;
  for (int64_t lo = 0; lo < n; lo += kRowsPerChunk) {
    const int64_t hi = std::min(n, lo + kRowsPerChunk);
    // Rows differ in length; interleaving them across workers keeps the two loads even.
    const int64_t rows = hi - lo;
    parallel_for(rows, params.threads, [&](int64_t r) { row(lo + (r % 2 == 0 ? r / 2 : rows - 1 - r / 2)); });
    for (int64_t i = lo; i < hi; ++i) done_pairs += static_cast<double>(n - i);
    if (progress && progress(std::min(1.0, done_pairs / total_pairs), "visibility"))
      fail(Status::Cancelled, "roadmap build cancelled by the progress callback while computing visibility");
  }
  return vis;
}

}  // namespace dronecine::roadmap
