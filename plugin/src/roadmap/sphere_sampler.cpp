// Sphere sampling of the static free space (Oskam et al. 2009, section 4.1): random seeds plus
// frontier points just outside accepted spheres, each grown to its clearance. Clearance
// queries run in parallel per batch; acceptance is sequential in index order, so the result
// depends only on the seed.
#include <cmath>
#include <deque>
#include <random>

#include "common/error.hpp"
#include "common/hash.hpp"
#include "roadmap/parallel.hpp"
#include "roadmap/roadmap.hpp"
#include "scene/scene.hpp"

namespace dronecine::roadmap {
namespace {

constexpr int kBatch = 128;

bool covered(const SphereGrid& grid, const std::vector<Sphere>& spheres, const Vec3& p) {
  bool inside = false;
  grid.for_each_at(p, [&](int32_t id) {
    inside = (p - spheres[id].centre).squaredNorm() < spheres[id].radius * spheres[id].radius;
    return !inside;
  });
  return inside;
}

// Radius of the largest safe-centre sphere at p: clearance to static geometry and to the
// flight bounds, minus the drone radius, capped. Negative when p is not a safe centre.
// The clearance is asked for only up to where the radius stops depending on it: beyond the
// nearer of the bounds and max_sphere_radius + drone_radius. The 1e-6 m margin keeps a capped
// answer (about the cap, within an ulp) on the same side of both clamps as the true clearance,
// so every radius is bit for bit what the uncapped query gives.
double free_radius(const scene::Scene& scene, const BuildParams& prm, const Vec3& p) {
  if (!scene.bounds().contains(p)) return -1.0;
  const double inner = scene.bounds().inner_distance(p);
  const double cap = std::min(inner, prm.max_sphere_radius + prm.drone_radius) + 1e-6;
  const double d = std::min(scene.static_clearance_within(p, cap), inner);
  return std::min(d - prm.drone_radius, prm.max_sphere_radius);
}

// Directions spread evenly on the unit sphere (Fibonacci lattice), turned by a random rotation
// so neighbouring spheres do not probe the same directions.
std::vector<Vec3> frontier_directions(int n, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  // A uniform random rotation (Shoemake) from our own generator: Eigen's UnitRandom uses std::rand.
  const double u1 = u(rng), u2 = u(rng) * 2 * geometry::kPi, u3 = u(rng) * 2 * geometry::kPi;
  const Eigen::Quaterniond rot(std::sqrt(u1) * std::cos(u3), std::sqrt(1 - u1) * std::sin(u2),
                               std::sqrt(1 - u1) * std::cos(u2), std::sqrt(u1) * std::sin(u3));
  std::vector<Vec3> dirs;
  dirs.reserve(n);
  const double golden = geometry::kPi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / n, r = std::sqrt(std::max(0.0, 1 - z * z));
    dirs.push_back(rot * Vec3(r * std::cos(golden * i), r * std::sin(golden * i), z));
  }
  return dirs;
}

std::vector<Sphere> drop_contained(const std::vector<Sphere>& in, const geometry::Aabb& bounds, double cell) {
  SphereGrid grid(bounds, cell);
  for (size_t i = 0; i < in.size(); ++i) grid.insert(static_cast<int32_t>(i), in[i]);
  std::vector<Sphere> out;
  for (size_t i = 0; i < in.size(); ++i) {
    const Sphere& s = in[i];
    bool inside_other = false;
    grid.for_each_at(s.centre, [&](int32_t j) {
      const Sphere& o = in[j];
      // Ties (identical spheres) keep the first one only.
      inside_other = static_cast<size_t>(j) != i && (s.centre - o.centre).norm() + s.radius <= o.radius &&
                     (o.radius > s.radius || static_cast<size_t>(j) < i);
      return !inside_other;
    });
    if (!inside_other) out.push_back(s);
  }
  return out;
}

class Sampler {
 public:
  Sampler(const scene::Scene& scene, const BuildParams& prm, const ProgressFn& progress)
      : scene_(scene), prm_(prm), progress_(progress), rng_(prm.seed),
        grid_(scene.bounds(), std::max(0.5, prm.max_sphere_radius)), pool_(prm.threads) {}

  std::vector<Sphere> run() {
    while (static_cast<int32_t>(spheres_.size()) < prm_.max_spheres) {
      std::vector<Vec3> cand;
      std::vector<char> random;
      gather(cand, random);
      if (cand.empty()) break;
      std::vector<double> radius(cand.size(), -1.0);
      pool_.for_each(static_cast<int64_t>(cand.size()), [&](int64_t i) {
        if (random[i] != 2) radius[i] = free_radius(scene_, prm_, cand[i]);
      });
      accept(cand, random, radius);
      report();
    }
    return spheres_;
  }

 private:
  void gather(std::vector<Vec3>& cand, std::vector<char>& random) {
    while (static_cast<int>(cand.size()) < kBatch && !frontier_.empty()) {
      const Vec3 p = frontier_.front();
      frontier_.pop_front();
      if (!covered(grid_, spheres_, p)) {
        cand.push_back(p);
        random.push_back(0);
      }
    }
    if (!cand.empty() || failures_ >= prm_.coverage_samples) return;
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const auto& b = scene_.bounds();
    while (static_cast<int>(cand.size()) < kBatch) {
      const Vec3 p = b.min + b.size().cwiseProduct(Vec3(u(rng_), u(rng_), u(rng_)));
      // 2 marks a seed already covered: counted as a failure in order, never queried.
      cand.push_back(p);
      random.push_back(covered(grid_, spheres_, p) ? 2 : 1);
    }
  }

  void accept(const std::vector<Vec3>& cand, const std::vector<char>& random, const std::vector<double>& radius) {
    for (size_t i = 0; i < cand.size(); ++i) {
      const bool is_random = random[i] != 0;
      if (random[i] == 2 || radius[i] < prm_.min_sphere_radius || covered(grid_, spheres_, cand[i])) {
        if (is_random) ++failures_;
        continue;
      }
      if (is_random) failures_ = 0;
      add({cand[i], radius[i]});
      if (static_cast<int32_t>(spheres_.size()) >= prm_.max_spheres) return;
    }
  }

  void add(const Sphere& s) {
    const auto id = static_cast<int32_t>(spheres_.size());
    spheres_.push_back(s);
    grid_.insert(id, s);
    const double out = s.radius + 0.5 * prm_.min_sphere_radius;
    for (const Vec3& d : frontier_directions(prm_.frontier_samples, rng_)) frontier_.push_back(s.centre + out * d);
  }

  void report() {
    const double f = static_cast<double>(failures_) / std::max(1, prm_.coverage_samples);
    fraction_ = std::max(fraction_, std::min(1.0, f));
    if (progress_ && progress_(fraction_, "spheres"))
      fail(Status::Cancelled, "roadmap build cancelled by the progress callback while sampling spheres");
  }

  const scene::Scene& scene_;
  const BuildParams& prm_;
  const ProgressFn& progress_;
  std::mt19937_64 rng_;
  SphereGrid grid_;
  WorkerPool pool_;
  std::vector<Sphere> spheres_;
  std::deque<Vec3> frontier_;
  int32_t failures_ = 0;
  double fraction_ = 0.0;
};

}  // namespace

void check_params(const BuildParams& p) {
  auto positive = [](double v, const char* name) {
    if (!(std::isfinite(v) && v > 0)) fail(Status::InvalidArgument, "roadmap settings: ", name, " must be > 0, got ", v);
  };
  positive(p.drone_radius, "drone_radius");
  positive(p.min_sphere_radius, "min_sphere_radius");
  positive(p.max_sphere_radius, "max_sphere_radius");
  if (p.max_sphere_radius < p.min_sphere_radius)
    fail(Status::InvalidArgument, "roadmap settings: max_sphere_radius (", p.max_sphere_radius,
         ") is below min_sphere_radius (", p.min_sphere_radius, ")");
  if (!(std::isfinite(p.min_portal_radius) && p.min_portal_radius >= 0))
    fail(Status::InvalidArgument, "roadmap settings: min_portal_radius must be >= 0, got ", p.min_portal_radius);
  if (!(std::isfinite(p.visibility_range) && p.visibility_range >= 0))
    fail(Status::InvalidArgument, "roadmap settings: visibility_range must be >= 0 (0 = all pairs), got ",
         p.visibility_range);
  auto in = [](int64_t v, int64_t lo, int64_t hi, const char* name) {
    if (v < lo || v > hi) fail(Status::InvalidArgument, "roadmap settings: ", name, " must be in ", lo, "..", hi, ", got ", v);
  };
  in(p.coverage_samples, 1, 1000000, "coverage_samples");
  in(p.max_spheres, 1, 40000, "max_spheres");
  in(p.frontier_samples, 0, 1000, "frontier_samples");
  in(p.visibility_rays, 1, 255, "visibility_rays");
  in(p.threads, 1, 64, "threads");
}

uint64_t params_hash(const BuildParams& p) {
  // threads is left out on purpose: results do not depend on it.
  common::Fnv1a h;
  h.add(p.seed);
  h.add(p.drone_radius);
  h.add(p.min_sphere_radius);
  h.add(p.max_sphere_radius);
  h.add(p.coverage_samples);
  h.add(p.max_spheres);
  h.add(p.frontier_samples);
  h.add(p.min_portal_radius);
  h.add(p.visibility_rays);
  h.add(p.visibility_range);
  return h.value();
}

std::vector<Sphere> sample_spheres(const scene::Scene& scene, const BuildParams& params, const ProgressFn& progress) {
  check_params(params);
  auto raw = Sampler(scene, params, progress).run();
  return drop_contained(raw, scene.bounds(), std::max(0.5, params.max_sphere_radius));
}

}  // namespace dronecine::roadmap
