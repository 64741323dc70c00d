// Sphere-to-sphere visibility (Oskam et al. 2009, section 4.2): the fraction of segments
// between random points of the two spheres that Embree finds unobstructed by static geometry.
// Dynamic obstacles are left out on purpose: they move, the rows are traced once.
#include "roadmap/visibility.hpp"

#include <cmath>
#include <random>

#include "common/error.hpp"
#include "common/hash.hpp"
#include "roadmap/parallel.hpp"
#include "roadmap/roadmap.hpp"
#include "scene/ray_scene.hpp"

namespace dronecine::roadmap {
namespace {

// Uniform points in the ball, seeded per sphere so a row does not depend on which rows were
// traced before it, nor on thread order.
void ball_points(const Sphere& s, int k, uint64_t seed, int32_t index, Vec3* out) {
  common::Fnv1a h;
  h.add(seed);
  h.add(index);
  std::mt19937_64 rng(h.value());
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int got = 0; got < k;) {
    const Vec3 v(u(rng), u(rng), u(rng));
    if (v.squaredNorm() <= 1.0) out[got++] = s.centre + s.radius * v;
  }
}

std::vector<Vec3> all_ball_points(const std::vector<Sphere>& spheres, const BuildParams& p) {
  std::vector<Vec3> pts(spheres.size() * static_cast<size_t>(p.visibility_rays));
  for (size_t i = 0; i < spheres.size(); ++i)
    ball_points(spheres[i], p.visibility_rays, p.seed, static_cast<int32_t>(i), pts.data() + i * p.visibility_rays);
  return pts;
}

// lo before hi, as the full matrix computed the gap (the subtraction order shows in the last bit).
bool in_range(const Sphere& a, const Sphere& b, double range) {
  return range <= 0 || (a.centre - b.centre).norm() - a.radius - b.radius <= range;
}

uint8_t fraction_byte(int seen, int k) { return static_cast<uint8_t>(std::lround(255.0 * seen / k)); }

}  // namespace

VisibilityRows::VisibilityRows(std::shared_ptr<const scene::RayScene> rays, const std::vector<Sphere>& spheres,
                               const BuildParams& params)
    : n_(static_cast<int32_t>(spheres.size())), rays_per_pair_(params.visibility_rays), range_(params.visibility_range),
      rays_(std::move(rays)), spheres_(spheres), points_(all_ball_points(spheres, params)),
      rows_(new std::atomic<uint8_t*>[spheres.size()]) {
  if (!rays_) fail(Status::Internal, "visibility rows need the scene's rays");
  for (int32_t i = 0; i < n_; ++i) rows_[i].store(nullptr, std::memory_order_relaxed);
}

VisibilityRows::VisibilityRows(const std::vector<Sphere>& spheres, std::vector<uint8_t> matrix)
    : n_(static_cast<int32_t>(spheres.size())), spheres_(spheres), rows_(new std::atomic<uint8_t*>[spheres.size()]) {
  if (matrix.size() != spheres.size() * spheres.size())
    fail(Status::Internal, "roadmap: visibility matrix has ", matrix.size(), " entries for ", spheres.size(), " spheres");
  for (int32_t i = 0; i < n_; ++i) {
    auto* r = new uint8_t[n_];
    std::copy_n(matrix.data() + static_cast<size_t>(i) * n_, n_, r);
    rows_[i].store(r, std::memory_order_relaxed);
  }
  ready_.store(n_, std::memory_order_relaxed);
}

VisibilityRows::~VisibilityRows() {
  for (int32_t i = 0; i < n_; ++i) delete[] rows_[i].load(std::memory_order_relaxed);
}

const uint8_t* VisibilityRows::row(int32_t a) const {
  if (const uint8_t* r = rows_[a].load(std::memory_order_acquire)) return r;
  std::vector<uint8_t> traced = trace_row(a);
  auto* mine = new uint8_t[n_];
  std::copy(traced.begin(), traced.end(), mine);
  uint8_t* expected = nullptr;
  if (rows_[a].compare_exchange_strong(expected, mine, std::memory_order_acq_rel, std::memory_order_acquire)) {
    ready_.fetch_add(1, std::memory_order_relaxed);
    return mine;
  }
  delete[] mine;  // another thread published the same bytes first
  return expected;
}

uint8_t VisibilityRows::pair(int32_t a, int32_t b) const {
  if (const uint8_t* r = rows_[a].load(std::memory_order_acquire)) return r[b];
  if (const uint8_t* r = rows_[b].load(std::memory_order_acquire)) return r[a];
  return trace_pair(a, b);
}

// Each segment runs from the lower-indexed sphere's point to the higher one's, as the full
// matrix always traced them: Embree's float ray from b to a is not bit-for-bit a to b.
std::vector<uint8_t> VisibilityRows::trace_row(int32_t a) const {
  const int k = rays_per_pair_;
  std::vector<int32_t> others;
  others.reserve(n_);
  for (int32_t j = 0; j < n_; ++j)
    if (j != a && in_range(spheres_[std::min(a, j)], spheres_[std::max(a, j)], range_)) others.push_back(j);
  std::vector<Vec3> from(others.size() * k), to(others.size() * k);
  for (size_t o = 0; o < others.size(); ++o) {
    const int32_t lo = std::min(a, others[o]), hi = std::max(a, others[o]);
    for (int r = 0; r < k; ++r) {
      from[o * k + r] = points_[static_cast<size_t>(lo) * k + r];
      to[o * k + r] = points_[static_cast<size_t>(hi) * k + r];
    }
  }
  std::vector<uint8_t> hit(from.size());
  rays_->occluded_many(from.data(), to.data(), from.size(), hit.data());
  std::vector<uint8_t> out(n_, 0);
  out[a] = 255;
  for (size_t o = 0; o < others.size(); ++o) {
    int seen = 0;
    for (int r = 0; r < k; ++r) seen += hit[o * k + r] ? 0 : 1;
    out[others[o]] = fraction_byte(seen, k);
  }
  return out;
}

uint8_t VisibilityRows::trace_pair(int32_t a, int32_t b) const {
  if (a == b) return 255;
  const int32_t lo = std::min(a, b), hi = std::max(a, b);
  if (!in_range(spheres_[lo], spheres_[hi], range_)) return 0;
  const int k = rays_per_pair_;
  int seen = 0;
  for (int r = 0; r < k; ++r)
    seen += rays_->occluded(points_[static_cast<size_t>(lo) * k + r], points_[static_cast<size_t>(hi) * k + r]) ? 0 : 1;
  return fraction_byte(seen, k);
}

std::vector<uint8_t> sphere_visibility_matrix(const scene::RayScene& rays, const std::vector<Sphere>& spheres,
                                              const BuildParams& params) {
  check_params(params);
  const auto n = static_cast<int64_t>(spheres.size());
  const int k = params.visibility_rays;
  const std::vector<Vec3> pts = all_ball_points(spheres, params);
  std::vector<uint8_t> vis(static_cast<size_t>(n * n), 0);
  // Row i writes only pairs (i, j > i) and their mirrors, so workers never share a byte.
  parallel_for(n, params.threads, [&](int64_t i) {
    vis[i * n + i] = 255;
    for (int64_t j = i + 1; j < n; ++j) {
      int seen = 0;
      if (in_range(spheres[i], spheres[j], params.visibility_range))
        for (int r = 0; r < k; ++r) seen += rays.occluded(pts[i * k + r], pts[j * k + r]) ? 0 : 1;
      vis[i * n + j] = vis[j * n + i] = fraction_byte(seen, k);
    }
  });
  return vis;
}

}  // namespace dronecine::roadmap
