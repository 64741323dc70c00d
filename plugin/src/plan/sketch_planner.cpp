// Sketch mode (paper 6.2): best-first search over virtual nodes (n, m), n a roadmap node and m
// an index of the resampled sketch S. (n1, m1) precedes (n2, m2) iff n1, n2 are adjacent and
// m1 < m2 <= m1 + W. Cost c(v_s) = c(v_b) + (m_s - m_b) |S[m_s] - n_s|, heuristic
// h_c(v_s) = c(v_s) / m_s (the average distance error), as the paper states. Indices only
// grow, so a self-intersecting sketch is followed loop by loop instead of short-circuited.
#include <algorithm>
#include <cmath>

#include "common/error.hpp"
#include "plan/planner.hpp"
#include "scene/scene.hpp"

namespace dronecine::plan {
namespace {

// Virtual nodes are stored densely (node x index); past this the sketch must be resampled coarser.
constexpr int64_t kMaxVirtualNodes = 64ll << 20;
// Approximate starts: portals of this many spheres nearest the unreachable sketch start.
constexpr int kSeedSpheres = 4;

}  // namespace

std::vector<Vec3> resample_sketch(const std::vector<Vec3>& sketch, double step) {
  std::vector<Vec3> out{sketch.front()};
  double carry = 0;  // distance walked since the last emitted point
  for (size_t i = 1; i < sketch.size(); ++i) {
    const Vec3 a = sketch[i - 1], d = sketch[i] - a;
    const double len = d.norm();
    double t = step - carry;
    for (; t < len; t += step) out.push_back(a + d * (t / len));
    carry = len - (t - step);
  }
  if ((out.back() - sketch.back()).norm() > 1e-9 * step) out.push_back(sketch.back());
  return out;
}

void check_request(const SketchRequest& r) {
  if (!(std::isfinite(r.resample_step) && r.resample_step > 0))
    fail(Status::InvalidArgument, "sketch resample_step must be > 0, got ", r.resample_step);
  if (r.window < 1 || r.window > 1000) fail(Status::InvalidArgument, "sketch window must be in 1..1000, got ", r.window);
  if (r.max_expansions < 1) fail(Status::InvalidArgument, "sketch max_expansions must be >= 1, got ", r.max_expansions);
  if (r.motion) roadmap::check_motion(*r.motion);
}

class SketchSearch {
 public:
  SketchSearch(Planner& pl, const PlanInputs& in, std::vector<Vec3> s, const SketchRequest& req)
      : pl_(pl), in_(in), req_(req), s_(std::move(s)), n_(in.map.node_count()), m_(static_cast<int64_t>(s_.size())) {}

  Path run() {
    Path out;
    in_.tags.update(in_.map, in_.scene.obstacles());
    in_.tags.tag_reachability(in_.map, req_.motion ? &*req_.motion : nullptr);
    bool exact = connect_endpoint(in_, s_.front(), start_) == EndpointState::Ok;
    has_goal_ = connect_endpoint(in_, s_.back(), goal_) == EndpointState::Ok;
    exact = exact && has_goal_;
    pl_.sketch_.reset(static_cast<size_t>((n_ + 2) * m_));
    mark_goal_links();
    const auto sources = seeds();
    if (sources.empty()) return status(out, PlanStatus::NoPath);
    const auto res = search(sources);
    out.expansions = res.expansions;
    if (res.timeout) return status(out, PlanStatus::Timeout);
    if (res.goal < 0) return status(out, PlanStatus::NoPath);
    for (int64_t v : pl_.sketch_.trace_back(res.goal)) {
      const auto id = static_cast<int32_t>(v / m_);
      out.nodes.push_back(id == n_ ? kStartNode : id == n_ + 1 ? kGoalNode : id);
      out.points.push_back(position(id));
      out.sketch_index.push_back(static_cast<int32_t>(v % m_));
    }
    out.cost = pl_.sketch_.g(static_cast<size_t>(res.goal));
    out.length = polyline_length(out.points);
    out.status = exact && out.nodes.front() == kStartNode && out.nodes.back() == kGoalNode ? PlanStatus::Exact
                                                                                          : PlanStatus::Approximate;
    return out;
  }

 private:
  static Path& status(Path& p, PlanStatus s) {
    p.status = s;
    return p;
  }

  // The paper's heuristic h_c = c / m, the average distance error so far, ranks the open list.
  // Ranking by c + h_c instead turns the search into uniform-cost search over all N x M
  // virtual nodes (3.9 s on the 30 x 30 m scene); the average error drives it along the sketch.
  double potential(int64_t v, double g) const {
    const int64_t m = v % m_;
    return m == 0 ? g : g / static_cast<double>(m);
  }

  Vec3 position(int32_t id) const { return id == n_ ? start_.p : id == n_ + 1 ? goal_.p : in_.map.node_centre(id); }

  bool is_goal(int64_t v) const { return has_goal_ ? v == goal_state() : v % m_ == m_ - 1; }

  // best_first (astar.hpp) on the sketch's own states (sketch_space.hpp), with the relaxation
  // inlined: successors come a window at a time, the index of each is known (no division to
  // recover it for the potential), and a state that cannot improve on g_u is passed over
  // before its distance is computed. Expansions, their order and every recorded cost are
  // best_first's (tests/plan/plan_golden_test.cpp holds the plans from before).
  SearchOutcome search(const std::vector<std::pair<int64_t, double>>& sources) {
    SketchSpace& ws = pl_.sketch_;
    SearchOutcome out;
    for (const auto& [v, g] : sources)
      if (ws.improves(static_cast<size_t>(v), g)) ws.relax(static_cast<size_t>(v), g, -1, potential(v, g));
    for (int64_t v = ws.pop(); v >= 0; v = ws.pop()) {
      if (is_goal(v)) {
        out.goal = v;
        return out;
      }
      if (++out.expansions > req_.max_expansions) {
        out.timeout = true;
        return out;
      }
      expand(v);
    }
    return out;
  }

  // The cost g_u + c is recorded when it improves state v, at sketch index ms > 0.
  void relax(int64_t v, int64_t ms, double c) {
    const double gv = g_u_ + c;
    if (pl_.sketch_.improves(static_cast<size_t>(v), gv))
      pl_.sketch_.relax(static_cast<size_t>(v), gv, v_, gv / static_cast<double>(ms));
  }

  void mark_goal_links() {
    const size_t total = static_cast<size_t>(n_) + 2;
    if (pl_.goal_mark_.size() < total) {
      pl_.goal_mark_.assign(total, 0);
      pl_.goal_link_.resize(total);
      pl_.goal_link_sphere_.resize(total);
    }
    ++pl_.goal_stamp_;
    if (!has_goal_) return;
    for (const Link& l : goal_.links) pl_.goal_mark_[l.node] = pl_.goal_stamp_;
  }

  std::vector<std::pair<int64_t, double>> seeds() {
    if (!start_.links.empty()) return {{static_cast<int64_t>(n_) * m_, 0.0}};
    // The sketch starts in an obstacle or off the roadmap: start from the nearest usable portals.
    std::vector<std::pair<double, int32_t>> by_dist;
    for (size_t i = 0; i < in_.map.spheres().size(); ++i)
      by_dist.push_back({(s_.front() - in_.map.spheres()[i].centre).norm() - in_.map.spheres()[i].radius,
                         static_cast<int32_t>(i)});
    const int k = std::min<int>(kSeedSpheres, static_cast<int>(by_dist.size()));
    std::partial_sort(by_dist.begin(), by_dist.begin() + k, by_dist.end());
    std::vector<std::pair<int64_t, double>> out;
    for (int i = 0; i < k; ++i)
      for (const int32_t* q = in_.map.portals_begin(by_dist[i].second); q != in_.map.portals_end(by_dist[i].second); ++q)
        if (in_.tags.node_ok(*q)) out.push_back({static_cast<int64_t>(*q) * m_, (position(*q) - s_.front()).norm()});
    return out;
  }

  // Successor (to, m_s) for every m_s in the window. Costs are >= 0 and fl(g_u + c) >= g_u,
  // so a state already at most g_u (or closed) cannot improve: its distance is not computed.
  void window(int32_t to, int64_t mb) {
    const Vec3 p = position(to);
    const int64_t hi = std::min<int64_t>(m_ - 1, mb + req_.window);
    const int64_t base = static_cast<int64_t>(to) * m_;
    for (int64_t ms = mb + 1; ms <= hi; ++ms) {
      if (!pl_.sketch_.improves(static_cast<size_t>(base + ms), g_u_)) continue;
      relax(base + ms, ms, (ms - mb) * (s_[ms] - p).norm());
    }
  }

  // Every neighbour's window fetched before any is read: the misses overlap instead of
  // queueing behind one another.
  void prefetch_windows(int32_t u, int64_t mb) const {
    const auto& map = in_.map;
    const int64_t hi = std::min<int64_t>(m_ - 1, mb + req_.window);
    for (const int32_t s : map.node_spheres(u))
      for (const int32_t* q = map.portals_begin(s); q != map.portals_end(s); ++q) {
        const int64_t base = static_cast<int64_t>(*q) * m_;
        pl_.sketch_.prefetch(static_cast<size_t>(base + mb + 1));
        pl_.sketch_.prefetch(static_cast<size_t>(base + hi));
      }
  }

  void expand(int64_t v) {
    const auto u = static_cast<int32_t>(v / m_);
    const int64_t mb = v % m_;
    if (u == n_ + 1) return;
    v_ = v;
    g_u_ = pl_.sketch_.g(static_cast<size_t>(v));
    if (u == n_) {
      for (const Link& l : start_.links) window(l.node, mb);
      if (has_goal_ && direct_link(in_, start_, goal_) && mb + req_.window >= m_ - 1) window_goal(mb);
      return;
    }
    const auto& map = in_.map;
    const auto& obstacles = in_.scene.obstacles();
    prefetch_windows(u, mb);
    // u's edges in the edge list's order, read from its two spheres' portal lists (as the
    // framing planner does: 4 bytes an entry instead of a 16-byte edge record).
    const double dr = map.params().drone_radius;
    for (const int32_t s : map.node_spheres(u)) {
      const bool touched = in_.tags.sphere_blocked(s);
      for (const int32_t* q = map.portals_begin(s); q != map.portals_end(s); ++q)
        if (*q != u && in_.tags.node_ok(*q) &&
            (!touched || in_.tags.segment_clear(obstacles, map.node_centre(u), map.node_centre(*q), dr)))
          window(*q, mb);
    }
    if (has_goal_ && pl_.goal_mark_[u] == pl_.goal_stamp_ && mb + req_.window >= m_ - 1) window_goal(mb);
  }

  // The inserted goal only exists at the last sketch index; when it exists the search ends
  // there, so an exact request ends exactly at the sketch's last point.
  int64_t goal_state() const { return static_cast<int64_t>(n_ + 1) * m_ + (m_ - 1); }
  // Successors advance the sketch index strictly (paper: m_s > m_b), the goal included: a
  // node already at the last index cannot be followed by the goal.
  void window_goal(int64_t mb) {
    if (mb >= m_ - 1) return;
    relax(goal_state(), m_ - 1, (m_ - 1 - mb) * (s_.back() - goal_.p).norm());
  }

  Planner& pl_;
  const PlanInputs& in_;
  const SketchRequest& req_;
  std::vector<Vec3> s_;
  const int32_t n_;
  const int64_t m_;
  Endpoint start_, goal_;
  bool has_goal_ = false;
  int64_t v_ = -1;  // the state being expanded, and its cost
  double g_u_ = 0;
};

Path Planner::plan_sketch(const PlanInputs& in, const std::vector<Vec3>& sketch, const SketchRequest& req) {
  check_request(req);
  if (sketch.size() < 2) fail(Status::InvalidArgument, "sketch needs at least 2 points, got ", sketch.size());
  for (size_t i = 0; i < sketch.size(); ++i)
    if (!geometry::finite(sketch[i])) fail(Status::InvalidArgument, "sketch point ", i, " is not finite");
  if (polyline_length(sketch) < 1e-9) fail(Status::Degenerate, "sketch has zero length (all points coincide)");
  // The size check comes before resampling: a far-away point must not allocate first.
  const double resampled = polyline_length(sketch) / req.resample_step + static_cast<double>(sketch.size()) + 1;
  if ((static_cast<double>(in.map.node_count()) + 2) * resampled > static_cast<double>(kMaxVirtualNodes))
    fail(Status::InvalidArgument, "sketch of length ", polyline_length(sketch), " m resampled every ", req.resample_step,
         " m gives ~", resampled, " points, too long for ", in.map.node_count(),
         " roadmap nodes: shorten the sketch or raise resample_step");
  auto s = resample_sketch(sketch, req.resample_step);
  return SketchSearch(*this, in, std::move(s), req).run();
}

}  // namespace dronecine::plan
