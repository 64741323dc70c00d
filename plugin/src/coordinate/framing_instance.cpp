#include "coordinate/framing_instance.hpp"

#include <algorithm>

#include "toric/toric_surface.hpp"
#include <vector>

namespace dronecine::coordinate {

FramingInstance::FramingInstance(const framing::Framing& f, const std::array<TargetPose, 2>& targets, double d_s)
    : framing_(f), targets_(targets), d_s_(d_s) {}

toric::DtsCoord FramingInstance::coord(const Vec3& u) const {
  const auto lerp = [](const framing::Interval& i, double t) { return i.lo + (i.hi - i.lo) * t; };
  framing::Interval alpha = framing_.alpha;
  if (framing_.target_count == 2) {
    // Targets closer than the framing assumes cannot be seen under its widest angles with the
    // safety distance kept: the interval is squeezed under the largest feasible alpha.
    const double top = 0.999 * toric::max_alpha(toric::TwoTargets{targets_[0].position, targets_[1].position, d_s_});
    if (alpha.hi > top) alpha = {std::min(alpha.lo, 0.8 * top), top};
  }
  return {lerp(alpha, u.x()), lerp(framing_.phi, u.y()), lerp(framing_.theta, u.z())};
}

Vec3 FramingInstance::at(const Vec3& u) const {
  const toric::DtsCoord c = coord(u);
  if (framing_.target_count == 1) {
    const TargetPose& t = targets_[framing_.subject];
    return toric::dts_to_world(toric::OneTarget{t.position, t.yaw, d_s_}, c);
  }
  return toric::dts_to_world(toric::TwoTargets{targets_[0].position, targets_[1].position, d_s_}, c);
}

std::array<Vec3, 8> FramingInstance::corners() const {
  std::array<Vec3, 8> out;
  for (int k = 0; k < 8; ++k) out[k] = at(Vec3(k & 1, k >> 1 & 1, k >> 2 & 1));
  return out;
}

bool FramingInstance::contains(const Vec3& p) const {
  toric::DtsCoord c;
  if (framing_.target_count == 1) {
    const TargetPose& t = targets_[framing_.subject];
    c = toric::world_to_dts(toric::OneTarget{t.position, t.yaw, d_s_}, p);
  } else {
    c = toric::world_to_dts(toric::TwoTargets{targets_[0].position, targets_[1].position, d_s_}, p);
  }
  const toric::DtsCoord lo = coord(Vec3::Zero()), hi = coord(Vec3::Ones());
  return c.alpha >= lo.alpha - 1e-9 && c.alpha <= hi.alpha + 1e-9 && framing_.phi.contains(c.phi) &&
         framing_.theta.contains(c.theta);
}

namespace {

// The 12 box edges as (start corner, axis).
constexpr int kEdges[12][2] = {{0, 0}, {2, 0}, {4, 0}, {6, 0}, {0, 1}, {1, 1}, {4, 1}, {5, 1}, {0, 2}, {1, 2}, {2, 2}, {3, 2}};
// Each edge is first sampled at this many intervals so that an edge entering and leaving
// the frustum (two crossings) is not mistaken for one lying wholly outside.
constexpr int kEdgeSamples = 8;
// A region's edges bulge beyond the sphere through its corners. The widest boxes of the
// library span 0.8 in theta (144 degrees of arc about a target): the arc's midpoint is then
// 0.7 R from the corners' centroid while the corners are 0.95 R from it, so 1.5x the corner
// radius bounds the region (tests compare with the full dichotomy on random frustums).
constexpr double kBulge = 1.5;

double bisect(const FramingInstance& r, const geometry::Frustum& f, Vec3 a, Vec3 b, bool a_in, double tol) {
  // Returns the crossing as a fraction between a (0) and b (1).
  double lo = 0, hi = 1;
  while (hi - lo > tol) {
    const double mid = 0.5 * (lo + hi);
    if (f.contains(r.at(a + (b - a) * mid)) == a_in) lo = mid;
    else hi = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

RegionVisibility classify(const FramingInstance& region, const geometry::Frustum& frustum, double tolerance,
                          bool quick) {
  // Quick answers from a sphere about the corners, grown by kBulge for the region's curved
  // edges: wholly beyond one plane is not visible, wholly inside every plane is fully visible.
  if (quick) {
    const auto corners = region.corners();
    Vec3 c = Vec3::Zero();
    for (const auto& p : corners) c += p;
    c /= 8.0;
    double r = 0;
    for (const auto& p : corners) r = std::max(r, (p - c).norm());
    r = r * kBulge + 1e-9;
    bool all_inside = true;
    for (const auto& pl : frustum.planes) {
      const double d = pl.n.dot(c) + pl.d;
      if (d < -r) return {Visibility::NotVisible, 0.0};
      all_inside &= d > r;
    }
    if (all_inside) return {Visibility::Full, 1.0};
  }
  double inside = 0;
  for (const auto& e : kEdges) {
    const Vec3 start(e[0] & 1, e[0] >> 1 & 1, e[0] >> 2 & 1);
    Vec3 dir = Vec3::Zero();
    dir[e[1]] = 1;
    Vec3 prev = start;
    bool prev_in = frustum.contains(region.at(prev));
    for (int s = 1; s <= kEdgeSamples; ++s) {
      const Vec3 next = start + dir * (static_cast<double>(s) / kEdgeSamples);
      const bool next_in = frustum.contains(region.at(next));
      double frac_in;  // of this piece
      if (prev_in == next_in) {
        frac_in = prev_in ? 1.0 : 0.0;
      } else {
        const double x = bisect(region, frustum, prev, next, prev_in, tolerance * kEdgeSamples);
        frac_in = prev_in ? x : 1 - x;
      }
      inside += frac_in / kEdgeSamples;
      prev = next;
      prev_in = next_in;
    }
  }
  RegionVisibility out;
  out.inside_fraction = inside / 12.0;
  out.visibility = out.inside_fraction >= 1.0 - 1e-12 ? Visibility::Full
                   : out.inside_fraction > 0          ? Visibility::Partial
                                                       : Visibility::NotVisible;
  return out;
}

namespace {

// Largest 6-connected component of the free samples of an n^3 grid (index (k n + j) n + i);
// its centroid in u.
std::optional<Vec3> largest_component(const std::vector<char>& free, int n) {
  const auto idx = [n](int i, int j, int k) { return (k * n + j) * n + i; };
  std::vector<int> label(free.size(), -1);
  Vec3 best_sum = Vec3::Zero();
  int best_count = 0;
  for (int start = 0; start < static_cast<int>(free.size()); ++start) {
    if (!free[start] || label[start] >= 0) continue;
    std::vector<int> stack{start};
    label[start] = start;
    Vec3 sum = Vec3::Zero();
    int count = 0;
    while (!stack.empty()) {
      const int c = stack.back();
      stack.pop_back();
      const int i = c % n, j = c / n % n, k = c / (n * n);
      sum += Vec3(i, j, k) / (n - 1);
      ++count;
      const int nb[6][3] = {{i - 1, j, k}, {i + 1, j, k}, {i, j - 1, k}, {i, j + 1, k}, {i, j, k - 1}, {i, j, k + 1}};
      for (const auto& q : nb) {
        if (q[0] < 0 || q[1] < 0 || q[2] < 0 || q[0] >= n || q[1] >= n || q[2] >= n) continue;
        const int m = idx(q[0], q[1], q[2]);
        if (free[m] && label[m] < 0) {
          label[m] = start;
          stack.push_back(m);
        }
      }
    }
    if (count > best_count) {
      best_count = count;
      best_sum = sum;
    }
  }
  if (best_count == 0) return std::nullopt;
  return best_sum / best_count;
}

Vec3 grid_u(int i, int j, int k, int n) { return Vec3(i, j, k) / (n - 1); }

}  // namespace

std::optional<Vec3> largest_free_part(const FramingInstance& region, const geometry::Frustum& frustum, int n) {
  n = std::max(n, 2);
  std::vector<char> free(n * n * n, 0);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) free[(k * n + j) * n + i] = !frustum.contains(region.at(grid_u(i, j, k, n)));
  return largest_component(free, n);
}

RegionSamples sample_region(const FramingInstance& region, int n) {
  RegionSamples s;
  s.grid_n = n = std::max(n, 2);
  s.edges.reserve(12 * (kEdgeSamples + 1));
  for (const auto& e : kEdges) {
    const Vec3 start(e[0] & 1, e[0] >> 1 & 1, e[0] >> 2 & 1);
    Vec3 dir = Vec3::Zero();
    dir[e[1]] = 1;
    s.edges.push_back(region.at(start));
    for (int k = 1; k <= kEdgeSamples; ++k) s.edges.push_back(region.at(start + dir * (static_cast<double>(k) / kEdgeSamples)));
  }
  s.grid.resize(static_cast<size_t>(n * n * n));
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) s.grid[static_cast<size_t>((k * n + j) * n + i)] = region.at(grid_u(i, j, k, n));
  return s;
}

RegionSamples translated(const RegionSamples& s, const Vec3& by) {
  RegionSamples t = s;
  for (Vec3& p : t.edges) p += by;
  for (Vec3& p : t.grid) p += by;
  return t;
}

Visibility visibility_of(const RegionSamples& s, const geometry::Frustum& frustum) {
  bool any_in = false, any_out = false;
  for (const Vec3& p : s.edges) (frustum.contains(p) ? any_in : any_out) = true;
  return !any_in ? Visibility::NotVisible : any_out ? Visibility::Partial : Visibility::Full;
}

std::optional<Vec3> largest_free_part(const RegionSamples& s, const geometry::Frustum& frustum) {
  std::vector<char> free(s.grid.size(), 0);
  for (size_t i = 0; i < s.grid.size(); ++i) free[i] = !frustum.contains(s.grid[i]);
  return largest_component(free, s.grid_n);
}

}  // namespace dronecine::coordinate
