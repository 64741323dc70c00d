// Framing mode (paper 6.1): A* on the roadmap between two inserted configurations, with arc
// length L = [1 + w_o O] D_tau, D_tau^2 = D_s^2 + D_h^2 in tau-space (alpha, phi, theta, z).
// The heuristic D_tau(n, goal) is admissible and consistent: L >= D_tau for every arc and
// D_tau is a metric. The Euclidean metric swaps D_tau for metres (Oskam et al. 2009).
#include <algorithm>
#include <cmath>
#include <cstring>
#include <optional>

#include "common/error.hpp"
#include "plan/planner.hpp"
#include "scene/scene.hpp"
#include "toric/drone_toric_space.hpp"

namespace dronecine::plan {

using Vec4 = Eigen::Vector4d;

namespace {

constexpr double kTwoPi = 2 * geometry::kPi;
constexpr double kInvTwoPi = 1 / kTwoPi;

// theta is periodic with period 2: theta = +1 and -1 are the same meridian behind A, so an
// arc crossing it is short, not 2 long. Without this the chart's seam would be a wall.
double theta_gap(double a, double b) {
  const double d = std::abs(a - b);
  return d > 1 ? 2 - d : d;
}

// tau-space of one plan: targets held static (the paper replans when they move). The DTS
// frame of the two targets is prepared once per plan (toric::DtsFrame).
class TauSpace {
 public:
  TauSpace(const FramingRequest& r, const scene::Scene& sc, double drone_radius) : r_(r) {
    // z_h - z_m: the highest and lowest drone centres the flight volume allows.
    z_span_ = std::max(1e-6, sc.ceiling_z() - sc.floor_z() - 2 * drone_radius);
    // One target: alpha is a radius in metres, normalised by the volume's diagonal instead of 2 pi.
    alpha_scale_ = r.target_count == 2 ? kTwoPi : sc.bounds().size().norm();
    inv_alpha_ = 1 / alpha_scale_;
    inv_z_ = 1 / z_span_;
    one_ = {r.target_a, r.target_yaw, r.safety_distance};
    if (r.target_count == 2 && r.metric == Metric::Tau) {
      try {
        two_.emplace(toric::TwoTargets{r.target_a, r.target_b, r.safety_distance});
      } catch (const Error&) {
        // Left empty: every coordinate is NaN, as world_to_dts would have thrown per call.
      }
    }
  }
  // (alpha, phi, theta, z); NaN where the toric chart is undefined (e.g. on the line AB).
  Vec4 at(const Vec3& p) const {
    try {
      if (r_.target_count == 2) {
        if (!two_) return Vec4::Constant(NAN);
        const toric::DtsCoord c = two_->to_dts(p);
        return {c.alpha, c.phi, c.theta, p.z()};
      }
      const toric::DtsCoord c = toric::world_to_dts(one_, p);
      return {c.alpha, c.phi, c.theta, p.z()};
    } catch (const Error&) {
      return Vec4::Constant(NAN);
    }
  }
  // D_tau. Multiplies by the reciprocal scales (a division each would cost more than the rest:
  // this runs for every open neighbour); the difference to dividing is an ulp.
  double distance(const double* a, const double* b) const {
    const double da = (a[0] - b[0]) * inv_alpha_, dp = (a[1] - b[1]) * kInvTwoPi, dt = theta_gap(a[2], b[2]) * kInvTwoPi;
    const double dh = (a[3] - b[3]) * inv_z_;
    return std::sqrt(da * da + dp * dp + dt * dt + dh * dh);
  }

 private:
  const FramingRequest& r_;
  double z_span_ = 1, alpha_scale_ = kTwoPi, inv_alpha_ = 1 / kTwoPi, inv_z_ = 1;
  std::optional<toric::DtsFrame> two_;
  toric::OneTarget one_;
};

}  // namespace

class FramingSearch {
 public:
  FramingSearch(Planner& pl, const PlanInputs& in, const FramingRequest& req)
      : pl_(pl), in_(in), req_(req), n_(in.map.node_count()), tau_space_(req, in.scene, in.map.params().drone_radius) {
    ta_ = in.map.nearest_sphere(req.target_a);
    tb_ = req.target_count == 2 ? in.map.nearest_sphere(req.target_b) : ta_;
    if (ta_ >= 0) vis_a_ = in.map.visibility_row(ta_);
    if (tb_ >= 0) vis_b_ = in.map.visibility_row(tb_);
  }

  Path run() {
    Path out;
    auto& tags = in_.tags;
    tags.update(in_.map, in_.scene.obstacles());
    tags.tag_reachability(in_.map, req_.motion ? &*req_.motion : nullptr);
    if (connect_endpoint(in_, req_.start, start_) == EndpointState::Collides) return status(out, PlanStatus::InvalidStart);
    if (connect_endpoint(in_, req_.goal, goal_) == EndpointState::Collides) return status(out, PlanStatus::InvalidGoal);
    direct_ = direct_link(in_, start_, goal_);
    if (!direct_ && (start_.links.empty() || goal_.links.empty())) return status(out, PlanStatus::NoPath);
    prepare();
    const auto res = astar(
        pl_.fs_, {{n_, 0.0}}, [&](int64_t u) { return u == n_ + 1; },
        [&](int64_t u, auto&& relax) { expand(static_cast<int32_t>(u), relax); },
        [&](int64_t v) { return heuristic(static_cast<int32_t>(v)); }, req_.max_expansions);
    out.expansions = res.expansions;
    if (res.timeout) return status(out, PlanStatus::Timeout);
    if (res.goal < 0) return status(out, PlanStatus::NoPath);
    for (int64_t s : trace_back(pl_.fs_, res.goal)) {
      const auto id = static_cast<int32_t>(s);
      out.nodes.push_back(id == n_ ? kStartNode : id == n_ + 1 ? kGoalNode : id);
      out.points.push_back(position(id));
    }
    out.cost = pl_.fs_.g(res.goal);
    out.length = polyline_length(out.points);
    out.status = PlanStatus::Exact;
    return out;
  }

 private:
  static Path& status(Path& p, PlanStatus s) {
    p.status = s;
    return p;
  }

  void prepare() {
    const size_t total = static_cast<size_t>(n_) + 2;
    pl_.fs_.reset(total);
    if (pl_.goal_mark_.size() < total) {
      pl_.goal_mark_.assign(total, 0);
      pl_.goal_link_.resize(total);
      pl_.goal_link_sphere_.resize(total);
    }
    if (req_.metric == Metric::Tau) prepare_tau_cache();
    ++pl_.goal_stamp_;
    for (const Link& l : goal_.links) {
      pl_.goal_mark_[l.node] = pl_.goal_stamp_;
      pl_.goal_link_[l.node] = l.length;
      pl_.goal_link_sphere_[l.node] = l.sphere;
    }
    if (req_.metric == Metric::Tau) {
      const double* g = tau(n_ + 1);
      std::copy(g, g + 4, tau_goal_);
    }
  }

  Vec3 position(int32_t id) const {
    return id == n_ ? req_.start : id == n_ + 1 ? req_.goal : in_.map.node_centre(id);
  }

  // The cached coordinates survive this plan when the next one has the same targets and
  // roadmap; anything else invalidates every entry.
  void prepare_tau_cache() {
    Planner::TauKey key{};
    key[0] = req_.target_count;
    key[1] = req_.target_a.x(), key[2] = req_.target_a.y(), key[3] = req_.target_a.z();
    key[8] = req_.safety_distance;
    if (req_.target_count == 2)
      key[4] = req_.target_b.x(), key[5] = req_.target_b.y(), key[6] = req_.target_b.z();
    else
      key[7] = req_.target_yaw;
    const uint64_t instance = in_.map.instance();
    std::memcpy(&key[9], &instance, sizeof(instance));
    const bool same = pl_.tau_key_set_ && std::memcmp(key.data(), pl_.tau_key_.data(), sizeof(key)) == 0;
    if (!same) {
      pl_.tau_key_ = key;
      pl_.tau_key_set_ = true;
      if (++pl_.tau_stamp_ == 0) {
        pl_.fs_.clear_tau();
        pl_.tau_stamp_ = 1;
      }
    }
    for (int32_t id : {n_, n_ + 1}) compute_tau(id);
  }

  void compute_tau(int32_t id) {
    const Vec4 t = tau_space_.at(position(id));
    auto& node = pl_.fs_.node(id);
    for (int k = 0; k < 4; ++k) node.tau[k] = t[k];
    node.tau_valid = pl_.tau_stamp_;
  }

  // A state seen in this plan had its coordinates validated when it was first relaxed.
  const double* tau(int32_t id) {
    if (!pl_.fs_.seen(id) && pl_.fs_.node(id).tau_valid != pl_.tau_stamp_) compute_tau(id);
    return pl_.fs_.node(id).tau;
  }

  // O(i, j) of the paper: how much the targets are hidden from the sphere holding the arc.
  // Reads the targets' rows (two contiguous rows stay in cache; a column would miss per arc).
  double occlusion(int32_t sphere) const {
    if (sphere < 0 || !vis_a_ || !vis_b_) return 1.0;
    return 1.0 - 0.5 * (vis_a_[sphere] / 255.0 + vis_b_[sphere] / 255.0);
  }

  double heuristic(int32_t v) {
    if (req_.metric == Metric::Euclidean) return (position(v) - req_.goal).norm();
    const double d = tau_space_.distance(tau(v), tau_goal_);
    return std::isfinite(d) ? d : 0.0;
  }

  // Arc from the node being expanded (cost g_u_, coordinates tau_i) to j: L = w D with
  // w = 1 + w_o O in [1, 2] and D = D_tau or metres.
  template <typename Relax>
  void relax_arc(Relax& relax, const double* tau_i, int32_t j, int32_t sphere, double metres) {
    // The heuristic is consistent, so a closed node never improves: skip its tau evaluation.
    if (pl_.fs_.closed(j)) return;
    const double d = req_.metric == Metric::Euclidean ? metres : tau_space_.distance(tau_i, tau(j));
    // w >= 1, so fl(w d) >= d and g_u + d bounds the new cost from below (exactly, in floating
    // point too): when even that does not improve j, skip the occlusion lookup (a random byte
    // of the n x n visibility matrix).
    if (!pl_.fs_.improves(j, g_u_ + d)) return;
    record(relax, j, sphere, weight(sphere) * d);
  }

  // relax_arc for a tau arc between portals of one sphere, whose weight w the caller took once.
  template <typename Relax>
  void relax_tau(Relax& relax, const double* tau_i, int32_t j, int32_t sphere, double w) {
    if (pl_.fs_.closed(j)) return;
    const double d = tau_space_.distance(tau_i, tau(j));
    if (!pl_.fs_.improves(j, g_u_ + d)) return;
    record(relax, j, sphere, w * d);
  }

  double weight(int32_t sphere) const { return 1.0 + req_.occlusion_weight * occlusion(sphere); }

  // The arc's sphere is kept with the cost it gives j: sphere_reached_through reads it back.
  template <typename Relax>
  void record(Relax& relax, int32_t j, int32_t sphere, double c) {
    if (!std::isfinite(c) || !pl_.fs_.improves(j, g_u_ + c)) return;
    pl_.fs_.node(j).via_sphere = sphere;
    relax(j, c);
  }

  // The sphere s of the arc u was reached through from its parent portal p, when every arc
  // of u inside s can be skipped exactly: p has an edge to each portal j of s, every arc in s
  // has the same weight w_s, and D is a metric, so g_p + w_s D(p, j) <= g_u + w_s D(u, j) by
  // the triangle inequality; p was expanded, so j already holds that cost or better. Only
  // when s is untouched by obstacles and regions: then p -> j is as usable as u -> j.
  // -1 when nothing can be skipped (u reached from the start, or s touched).
  int32_t sphere_reached_through(int32_t u) const {
    const int64_t p = pl_.fs_.parent(u);
    if (p < 0 || p >= n_) return -1;
    const int32_t s = pl_.fs_.node(u).via_sphere;
    return in_.tags.sphere_blocked(s) ? -1 : s;
  }

  template <typename Relax>
  void expand(int32_t u, Relax& relax) {
    const auto& map = in_.map;
    const int32_t goal = n_ + 1;
    const double* tu = req_.metric == Metric::Tau ? tau(u) : nullptr;
    g_u_ = pl_.fs_.g(u);
    if (u == n_) {
      for (const Link& l : start_.links) relax_arc(relax, tu, l.node, l.sphere >= 0 ? l.sphere : start_.occlusion_sphere, l.length);
      if (direct_) relax_arc(relax, tu, goal, start_.spheres.front(), (req_.goal - req_.start).norm());
      return;
    }
    const auto& obstacles = in_.scene.obstacles();
    const int32_t skip = sphere_reached_through(u);
    if (req_.metric == Metric::Tau) {
      // The edges of u, sphere by sphere in the edge list's order, read from the spheres'
      // portal lists (4 bytes an entry, ~180 kB for 22k nodes) rather than the 16-byte edge
      // records (4.7 MB): tau arcs need no stored length, and one weight serves a sphere.
      const double dr = map.params().drone_radius;
      for (const int32_t s : map.node_spheres(u)) {
        if (s == skip) continue;
        const bool touched = in_.tags.sphere_blocked(s);
        const double w = weight(s);
        for (const int32_t* q = map.portals_begin(s); q != map.portals_end(s); ++q)
          if (*q != u && in_.tags.node_ok(*q) &&
              (!touched || in_.tags.segment_clear(obstacles, map.node_centre(u), map.node_centre(*q), dr)))
            relax_tau(relax, tu, *q, s, w);
      }
    } else {
      for (const roadmap::Edge* e = map.edges_begin(u); e != map.edges_end(u); ++e)
        if (e->sphere != skip && in_.tags.node_ok(e->to) && in_.tags.edge_ok(map, obstacles, u, *e))
          relax_arc(relax, tu, e->to, e->sphere, e->length);
    }
    if (pl_.goal_mark_[u] == pl_.goal_stamp_) {
      const int32_t s = pl_.goal_link_sphere_[u];
      relax_arc(relax, tu, goal, s >= 0 ? s : goal_.occlusion_sphere, pl_.goal_link_[u]);
    }
  }

  Planner& pl_;
  const PlanInputs& in_;
  const FramingRequest& req_;
  const int32_t n_;
  TauSpace tau_space_;
  int32_t ta_ = -1, tb_ = -1;
  const uint8_t* vis_a_ = nullptr;
  const uint8_t* vis_b_ = nullptr;
  Endpoint start_, goal_;
  bool direct_ = false;
  double g_u_ = 0;
  double tau_goal_[4] = {0, 0, 0, 0};
};

void check_request(const FramingRequest& r) {
  if (!geometry::finite(r.start)) fail(Status::InvalidArgument, "request start is not finite");
  if (!geometry::finite(r.goal)) fail(Status::InvalidArgument, "request goal is not finite");
  if (r.metric != Metric::Tau && r.metric != Metric::Euclidean)
    fail(Status::InvalidArgument, "request metric must be 0 (tau) or 1 (euclidean), got ", static_cast<int>(r.metric));
  if (r.target_count != 1 && r.target_count != 2)
    fail(Status::InvalidArgument, "request target_count must be 1 or 2, got ", r.target_count);
  if (!geometry::finite(r.target_a) || !geometry::finite(r.target_b) || !std::isfinite(r.target_yaw))
    fail(Status::InvalidArgument, "request targets are not finite");
  if (r.target_count == 2 && (r.target_a - r.target_b).norm() < 1e-6)
    fail(Status::Degenerate, "request target_a and target_b coincide: the Drone Toric Space needs two distinct targets");
  if (!(std::isfinite(r.safety_distance) && r.safety_distance > 0))
    fail(Status::InvalidArgument, "request safety_distance must be > 0, got ", r.safety_distance);
  if (!(r.occlusion_weight >= 0 && r.occlusion_weight <= 1))
    fail(Status::InvalidArgument, "request occlusion_weight must be in [0, 1], got ", r.occlusion_weight);
  if (r.max_expansions < 1) fail(Status::InvalidArgument, "request max_expansions must be >= 1, got ", r.max_expansions);
  if (r.motion) roadmap::check_motion(*r.motion);
}

Path Planner::plan_framing(const PlanInputs& in, const FramingRequest& req) {
  check_request(req);
  return FramingSearch(*this, in, req).run();
}

}  // namespace dronecine::plan
