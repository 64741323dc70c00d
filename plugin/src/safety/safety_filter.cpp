#include "safety/safety_filter.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <unordered_map>

namespace dronecine::safety {

namespace {

constexpr double kGravity = 9.80665;
// A violated condition asks the drone to open the gap at this rate per metre of intrusion
// (1/s): about one autopilot response time per 10 cm, fast without a jolt.
constexpr double kRecoveryRate = 2.0;
// Conditions met to within this (m/s) count as met: below the navdata's velocity resolution.
constexpr double kFeasibilityTol = 1e-9;
// Only the most binding conditions enter the exact solver (3 variables: at most 3 are active
// at the optimum, the rest are checked).
constexpr size_t kMaxConditions = 10;
// s: how much later than now a full escape out of a moving hazard's line may start and still
// count (closest-approach condition). Beyond the response time it covers what the held-command
// model leaves out: the framing yaw turning the body's tilt box away from the escape, and a
// controller that leans back into the line before the escape starts.
constexpr double kEscapeDelay = 1.0;
// s: while the filter binds, it turns the body to put the binding direction on the tilt box's
// diagonal (sqrt 2 times the tilt along an edge) at the rate that would get there in this time.
constexpr double kYawAlignTime = 0.3;
// Where no command meets every condition, the least relaxation found is widened by this much
// (absolute, in the conditions' units, and as a share of it) before projecting: 5 mm or 2%,
// far below the margin, far above the 1e-4 the bisection stops at.
constexpr double kRelaxSlack = 5e-3, kRelaxShare = 0.02;
// A row within this of its bound at the least relaxation is one the sliver is made of.
constexpr double kTightRow = 1e-3;

// An actor can turn at the drone at any moment (every waypoint of the stress paths is a sudden
// turn), and until the autopilot has responded (T) nothing the filter commands moves the drone:
// the actor's present speed times T is room the drone cannot count on. Only for actors: props
// move on their predicted lines and the other drones are the director's own. The reported
// clearance and the radius + margin the escape acts at are unchanged.
double standoff(const Hazard& h, double T) {
  return h.kind == HazardKind::Target ? T * std::hypot(h.velocity.x(), h.velocity.y()) : 0;
}

Vec3 right_of(double yaw) { return {std::cos(yaw), std::sin(yaw), 0}; }
Vec3 forward_of(double yaw) { return {-std::sin(yaw), std::cos(yaw), 0}; }

struct Row {
  Vec3 g;
  double b;
};

bool feasible(const std::vector<Row>& rows, const Vec3& u) {
  for (const Row& r : rows)
    if (r.g.dot(u) < r.b - kFeasibilityTol) return false;
  return true;
}

// Exact least-squares projection of u0 onto {u : g_i . u >= b_i} in R^3: the optimum is the
// projection onto the affine hull of at most 3 active rows, so every such set is a candidate
// and the nearest feasible one wins (the first in the order below among equals). nullopt when
// no candidate is feasible.
//
// One Projector serves every projection of one filter_command call: the same u0 and the same
// rows (by index) each time, only the bounds b move with the relaxation and rows are appended
// when the solution breaks a condition left out. Trying all C(n, <= 3) row sets (about 700
// for 16 rows) in each of the bisection's up to 30 projections cost a drone near the actors
// 0.2-1 ms a step. The answer is still that enumeration's, bit for bit (each candidate is
// computed by the same Eigen expressions on the same inputs and kept by the same test), but
// most candidates are never computed, on proof that they cannot change it:
// - a dual active-set solve (Goldfarb-Idnani with the identity Hessian) finds the projection
//   and its active set. That set's candidate, if feasible, bounds the winner's distance, and
//   with the solve's multipliers (weak duality) every candidate that passes the test within
//   that distance lies within a few tolerances of the projection: a well-conditioned set with
//   a row whose plane passes farther away is skipped (typically all but the active set's);
// - where the solve finds the rows infeasible, its Farkas certificate (nonnegative weights
//   y with sum y_i g_i = 0 and sum y_i b_i > 0) is checked with margins for rounding: no u the
//   limit rows allow, whatever its arithmetic, then meets every row within the tolerance, so
//   no candidate is feasible.
// Whatever the solve does not prove (borderline, ill-conditioned) is enumerated as before;
// the solve only decides how much work is skipped, never the answer
// (tests/safety/safety_filter_test.cpp compares with the enumeration of every set).
class Projector {
 public:
  // reach: a bound on |u| for every u that meets the rows' first six (the limit box) within
  // kFeasibilityTol.
  Projector(const Vec3& u0, double reach) : u0_(u0), reach_(reach) {}

  std::optional<Vec3> project(const std::vector<Row>& rows) {
    if (feasible(rows, u0_)) return u0_;
    adopt(rows);
    const size_t n = rows.size();
    std::optional<Vec3> best;
    double best_d = INFINITY;
    const auto consider = [&](uint64_t key) {
      Candidate& c = candidate(key);
      if (!c.independent) return;
      const int k = c.k;
      bool same = c.solved;
      for (int r = 0; r < k && same; ++r) same = rows[c.idx[r]].b == c.b[r];
      if (!same) {
        SmallVector b(k);
        for (int r = 0; r < k; ++r) b[r] = c.b[r] = rows[c.idx[r]].b;
        const SmallVector lambda = c.lu.solve(b - c.A * u0_);
        c.u = u0_ + c.A.transpose() * lambda;
        c.d = (c.u - u0_).squaredNorm();
        c.solved = true;
      }
      if (c.d < best_d && feasible(rows, c.u)) best_d = c.d, best = c.u;
    };
    const auto every_set = [&]() {
      ++stats_.enumerated;
      for (size_t i = 0; i < n; ++i) {
        consider(key_of(static_cast<int>(i), -1, -1));
        for (size_t j = i + 1; j < n; ++j) {
          consider(key_of(static_cast<int>(i), static_cast<int>(j), -1));
          for (size_t l = j + 1; l < n; ++l) consider(key_of(static_cast<int>(i), static_cast<int>(j), static_cast<int>(l)));
        }
      }
      return best;
    };
    const Dual dual = solve_dual(rows);
    ++stats_.projections;
    if (dual.outcome == Dual::Infeasible && certified_infeasible(rows, dual)) {
      ++stats_.certified_infeasible;
      return std::nullopt;
    }
    double bound = INFINITY;  // the distance of a feasible candidate: the winner's is no larger
    uint64_t bound_key = 0;
    if (dual.outcome == Dual::Feasible && dual.k > 0) {
      int sorted[3] = {dual.active[0], dual.active[1], dual.active[2]};
      for (int a = 1; a < dual.k; ++a)
        for (int b = a; b > 0 && sorted[b - 1] > sorted[b]; --b) std::swap(sorted[b - 1], sorted[b]);
      bound_key = key_of(sorted[0], dual.k > 1 ? sorted[1] : -1, dual.k > 2 ? sorted[2] : -1);
      consider(bound_key);
      bound = best_d;
      best.reset();
      best_d = INFINITY;
    }
    if (!(bound < INFINITY)) {
      return every_set();
    }
    // Which rows a winner can be made of. With the solve's multipliers clamped to y >= 0 and
    // w = u0 + sum y_a g_a, any u meeting every row within tau_i has (weak duality)
    //   |u - u0|^2 >= |u - w|^2 + |w - u0|^2 + 2 sum y_a (b_a - tau_a - g_a . w),
    // so a candidate that passes the test and is no farther than the bound lies within rho of
    // w, rho^2 = bound - |w - u0|^2 - 2 sum y_a (b_a - tau_a - g_a . w) (about 2 tol sum y:
    // w is the projection); each of its rows passes within |g| (rho + its rounding) of w.
    // A well-conditioned set with a row farther from w cannot win; ill-conditioned sets and
    // rows of tiny |g| (whose computed planes carry b's rounding over |g|) are always kept.
    const double slack_d = bound * (1 + kBoundSlack) + kBoundFloor;
    Vec3 w = u0_;
    double y[3] = {0, 0, 0};
    for (int a = 0; a < dual.k; ++a) y[a] = std::max(0.0, dual.mult[a]), w += y[a] * rows[dual.active[a]].g;
    double rho2 = slack_d - (w - u0_).squaredNorm();
    for (int a = 0; a < dual.k; ++a) {
      const Row& row = rows[dual.active[a]];
      const double tau = kFeasibilityTol + kRoundingShare * (std::abs(row.b) + row.g.norm() * (reach_ + w.norm()) + 1);
      rho2 -= 2 * y[a] * (row.b - tau - row.g.dot(w));
    }
    if (!(rho2 > -kBoundFloor)) {  // the bound and the multipliers disagree: trust neither
      return every_set();
    }
    double b_max = 0;
    for (const Row& row : rows) b_max = std::max(b_max, std::abs(row.b));
    const double rho = std::sqrt(std::max(0.0, rho2)) + kCandidateError * (1 + b_max);
    near_.clear();
    for (size_t i = 0; i < n; ++i) {
      const Row& row = rows[i];
      const double gn = row.g.norm();
      const double off = std::abs(row.g.dot(w) - row.b) - kRoundingShare * (std::abs(row.b) + gn * w.norm() + 1);
      if (gn * gn > kTinyRow && off > gn * rho) continue;
      near_.push_back(static_cast<int>(i));
    }
    keys_.assign(ill_.begin(), ill_.end());
    keys_.push_back(bound_key);
    for (size_t a = 0; a < near_.size(); ++a) {
      keys_.push_back(key_of(near_[a], -1, -1));
      for (size_t b = a + 1; b < near_.size(); ++b) {
        keys_.push_back(key_of(near_[a], near_[b], -1));
        for (size_t c = b + 1; c < near_.size(); ++c) keys_.push_back(key_of(near_[a], near_[b], near_[c]));
      }
    }
    std::sort(keys_.begin(), keys_.end());
    keys_.erase(std::unique(keys_.begin(), keys_.end()), keys_.end());
    stats_.candidates += keys_.size();
    for (uint64_t key : keys_) consider(key);
    return best;
  }

  struct Stats {
    size_t projections = 0, certified_infeasible = 0, enumerated = 0, candidates = 0;
  };
  const Stats& stats() const { return stats_; }

 private:
  // Margins, each far above the rounding it covers. A set with a row of |g|^2 > kTinyRow and
  // Gram condition number below kConditionLimit has its smallest eigenvalue above 3e-11, so
  // its computed candidate is within about 1e-10 (|b| + 2) of the exact one (solve error
  // cond eps |u - u0| plus b's rounding over sqrt(lambda_min)): kCandidateError (1 + max |b|). The bound's distance is inflated by kBoundSlack
  // of itself plus kBoundFloor (m^2 of u); kRoundingShare is a dot product's rounding per unit
  // of its terms' size. Sets above the condition limit are always computed.
  static constexpr double kBoundSlack = 1e-6, kBoundFloor = 1e-7, kConditionLimit = 1e6, kTinyRow = 1e-4;
  static constexpr double kCandidateError = 1e-8, kRoundingShare = 1e-12;

  // Sizes known at run time (so Eigen takes the code paths of MatrixXd, whose arithmetic the
  // enumeration was written with) with at most 3 rows kept inline: no heap per candidate.
  using SmallMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 3, 3>;
  using SmallVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 3, 1>;
  struct Candidate {
    bool factored = false, independent = false, solved = false;
    int k = 0;
    size_t idx[3] = {0, 0, 0};
    SmallMatrix A;
    Eigen::FullPivLU<SmallMatrix> lu;
    double b[3] = {0, 0, 0};  // the bounds u was solved for
    Vec3 u = Vec3::Zero();
    double d = 0;
  };

  // The enumeration's order (i, then (i, j), then (i, j, l), i < j < l) as an integer order.
  static uint64_t key_of(int i, int j, int l) {
    return (static_cast<uint64_t>(i) << 42) | (static_cast<uint64_t>(j + 1) << 21) | static_cast<uint64_t>(l + 1);
  }

  // The row directions seen so far; a call whose rows disagree with them (not the filter's
  // use) starts afresh, so a cached factorisation always belongs to the rows it is used with.
  void adopt(const std::vector<Row>& rows) {
    bool same = rows.size() >= g_.size();
    for (size_t i = 0; i < g_.size() && same; ++i) same = rows[i].g == g_[i];
    if (!same) {
      g_.clear();
      cache_.clear();
      ill_.clear();
    }
    const size_t old = g_.size();
    if (old == rows.size()) return;
    for (size_t i = old; i < rows.size(); ++i) g_.push_back(rows[i].g);
    // The ill-conditioned sets among those with a new row. With M = A A^T (the Gram matrix),
    // cond(M) <= trace(M) trace(M^-1) = trace(M) trace(adj M) / det M, and for at most three
    // rows trace(adj M) is the sum of the squared cross products (of the rows, 2 x 2 minors).
    const size_t n = g_.size();
    const auto ill = [&](double trace, double adj, double det) { return !(det > 0) || trace * adj > kConditionLimit * det; };
    for (size_t i = 0; i < n; ++i) {
      const double ii = g_[i].squaredNorm();
      if (i >= old && ill(ii, 1, ii)) ill_.push_back(key_of(static_cast<int>(i), -1, -1));
      for (size_t j = i + 1; j < n; ++j) {
        const Vec3 cij = g_[i].cross(g_[j]);
        const double jj = g_[j].squaredNorm(), xij = cij.squaredNorm();
        if (j >= old && ill(ii + jj, ii + jj, xij)) ill_.push_back(key_of(static_cast<int>(i), static_cast<int>(j), -1));
        for (size_t l = std::max(j + 1, old); l < n; ++l) {
          const double t = cij.dot(g_[l]);
          const double adj = xij + g_[i].cross(g_[l]).squaredNorm() + g_[j].cross(g_[l]).squaredNorm();
          if (ill(ii + jj + g_[l].squaredNorm(), adj, t * t))
            ill_.push_back(key_of(static_cast<int>(i), static_cast<int>(j), static_cast<int>(l)));
        }
      }
    }
  }

  Candidate& candidate(uint64_t key) {
    Candidate& c = cache_[key];
    if (!c.factored) {
      const int i = static_cast<int>(key >> 42), j = static_cast<int>((key >> 21) & 0x1fffff) - 1,
                l = static_cast<int>(key & 0x1fffff) - 1;
      c.k = 1 + (j >= 0) + (l >= 0);
      c.idx[0] = static_cast<size_t>(i);
      c.idx[1] = static_cast<size_t>(std::max(j, 0));
      c.idx[2] = static_cast<size_t>(std::max(l, 0));
      c.A.resize(c.k, 3);
      for (int r = 0; r < c.k; ++r) c.A.row(r) = g_[c.idx[r]].transpose();
      const SmallMatrix AAt = c.A * c.A.transpose();
      c.lu.compute(AAt);
      c.independent = c.lu.rank() >= c.k;
      c.factored = true;
    }
    return c;
  }

  // Goldfarb-Idnani's dual method for min |u - u0|^2 / 2 subject to the rows (Hessian I, so
  // the step directions come from the active normals' Gram matrix, at most 3 x 3). It starts
  // at u0 and adds the most violated row until none is, dropping rows whose multipliers would
  // turn negative; a violated row that is a nonpositive combination of the active ones
  // proves the rows infeasible.
  struct Dual {
    enum Outcome { Feasible, Infeasible, Unknown } outcome = Unknown;
    int k = 0;
    int active[3] = {-1, -1, -1};
    double mult[3] = {0, 0, 0};
    int violated = -1;  // Infeasible: g_violated = sum_j r_j g_active[j], r_j <= 0
    double r[3] = {0, 0, 0};
  };

  Dual solve_dual(const std::vector<Row>& rows) const {
    Dual s;
    Vec3 x = u0_;
    const int n = static_cast<int>(rows.size());
    // Coefficients of v's projection onto the active normals' span (Gram solve) and the rest.
    const auto split = [&](const Vec3& v, double* coef, Vec3& rest) {
      rest = v;
      if (s.k == 0) return true;
      Eigen::Matrix3d M = Eigen::Matrix3d::Identity();
      Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
      for (int a = 0; a < s.k; ++a) {
        rhs[a] = rows[s.active[a]].g.dot(v);
        for (int b = 0; b < s.k; ++b) M(a, b) = rows[s.active[a]].g.dot(rows[s.active[b]].g);
      }
      const Eigen::Vector3d c = M.ldlt().solve(rhs);
      if (!c.allFinite()) return false;
      for (int a = 0; a < s.k; ++a) coef[a] = c[a], rest -= c[a] * rows[s.active[a]].g;
      return true;
    };
    for (int iter = 0; iter < 4 * n + 8; ++iter) {
      int p = -1;
      double worst = -kAddTol;
      for (int i = 0; i < n; ++i) {
        bool active = false;
        for (int a = 0; a < s.k; ++a) active |= s.active[a] == i;
        if (active) continue;
        const double gn = rows[i].g.norm();
        if (!(gn > 0)) continue;
        const double v = (rows[i].g.dot(x) - rows[i].b) / gn;
        if (v < worst) worst = v, p = i;
      }
      if (p < 0) {
        s.outcome = Dual::Feasible;
        return s;
      }
      const Vec3& gp = rows[p].g;
      double mp = 0;  // the multiplier of p while it is being added
      for (int inner = 0; inner < 8; ++inner) {
        double r[3] = {0, 0, 0};
        Vec3 z;
        if (!split(gp, r, z)) return s;
        double t1 = INFINITY;
        int drop = -1;
        for (int a = 0; a < s.k; ++a)
          if (r[a] > 0 && s.mult[a] / r[a] < t1) t1 = s.mult[a] / r[a], drop = a;
        const double zz = z.squaredNorm();
        const double t2 = zz > kSpanTol * gp.squaredNorm() ? (rows[p].b - gp.dot(x)) / z.dot(gp) : INFINITY;
        if (!(t1 < INFINITY) && !(t2 < INFINITY)) {
          s.outcome = Dual::Infeasible;
          s.violated = p;
          for (int a = 0; a < s.k; ++a) s.r[a] = r[a];
          return s;
        }
        const double t = std::min(t1, t2);
        if (t2 < INFINITY) x += t * z;
        for (int a = 0; a < s.k; ++a) s.mult[a] -= t * r[a];
        mp += t;
        if (t2 <= t1) {
          if (s.k == 3) return s;  // cannot happen in exact arithmetic: z = 0 with 3 active rows
          s.active[s.k] = p;
          s.mult[s.k] = mp;
          ++s.k;
          break;
        }
        for (int a = drop; a + 1 < s.k; ++a) s.active[a] = s.active[a + 1], s.mult[a] = s.mult[a + 1];
        --s.k;
        s.active[s.k] = -1;
        if (inner == 7) return s;
      }
    }
    return s;
  }

  // The certificate's weights: y = 1 on the violated row, -r_j on the active ones. With
  // R = sum y_i g_i (zero but for rounding) and every u that meets the limit rows within the
  // tolerance inside |u| <= reach, meeting all rows within it would need
  // sum y_i b_i - tol sum y_i <= R . u <= |R| reach; the margin covers the feasibility test's
  // own rounding (a few ulps of |g||u| + |b| per row) many times over.
  bool certified_infeasible(const std::vector<Row>& rows, const Dual& s) const {
    double y[4] = {1, 0, 0, 0};
    int idx[4] = {s.violated, -1, -1, -1};
    for (int a = 0; a < s.k; ++a) {
      if (!(s.r[a] <= 0)) return false;
      y[a + 1] = -s.r[a];
      idx[a + 1] = s.active[a];
    }
    Vec3 R = Vec3::Zero();
    double yb = 0, ysum = 0, scale = 0;
    for (int a = 0; a <= s.k; ++a) {
      const Row& row = rows[idx[a]];
      R += y[a] * row.g;
      yb += y[a] * row.b;
      ysum += y[a];
      scale += y[a] * (row.g.norm() * reach_ + std::abs(row.b) + 1);
    }
    return yb - kFeasibilityTol * ysum - R.norm() * reach_ > 1e-12 * scale;
  }

  // Rows violated by less than this (per unit of |g|) are left to the enumeration's test.
  static constexpr double kAddTol = 1e-12;
  // A violated row whose part outside the active span is below this share is in the span.
  static constexpr double kSpanTol = 1e-20;

  Vec3 u0_;
  double reach_;
  std::vector<Vec3> g_;
  std::unordered_map<uint64_t, Candidate> cache_;
  std::vector<uint64_t> ill_, keys_;
  std::vector<int> near_;
  Stats stats_;
};

// The drone's limits in u: body roll and pitch fractions and the vertical fraction in [-1, 1].
std::vector<Row> limit_rows(double yaw) {
  const Vec3 r = right_of(yaw), f = forward_of(yaw), z = Vec3::UnitZ();
  return {{r, -1}, {-r, -1}, {f, -1}, {-f, -1}, {z, -1}, {-z, -1}};
}

// The largest g . u any command within the limits reaches: the box |roll|, |pitch|, |vertical|
// <= 1 in body axes, whose axes are orthonormal.
double best_value(const Vec3& g, double yaw) {
  return std::abs(g.dot(right_of(yaw))) + std::abs(g.dot(forward_of(yaw))) + std::abs(g.z());
}

// The design model's response integrals per horizontal axis (tilt relaxing with tau from
// tilt0 to max_tilt u, v' = g tilt - drag v), from the state at 0 to time t:
//   position(t) = p + v a1 + g tilt0 g2 + g max_tilt u h,   velocity(t) = e^{-drag t} v + ...
// a1 = int_0^t e^{-drag s} ds, g2 = int_0^t a2, h = int_0^t (a1(s) - a2(s)) ds with
// a2(s) = int_0^s e^{-drag (s - r)} e^{-r/tau} dr.
struct Response {
  double a1, g2, h;
};
Response response(const control::QuadrotorModel& m, double t) {
  const double tau = m.attitude_time_constant, et = std::exp(-t / tau);
  double d = m.drag;
  if (std::abs(d - 1 / tau) < 1e-6) d += 1e-5;  // the integrals' removable singularity
  if (d < 1e-9) {
    const double g2 = tau * t - tau * tau * (1 - et);
    return {t, g2, t * t / 2 - g2};
  }
  const double a1 = (1 - std::exp(-d * t)) / d;
  const double g2 = (tau * (1 - et) - a1) / (d - 1 / tau);
  return {a1, g2, (t - a1) / d - g2};
}

}  // namespace

Vec3 coasting(const FilterState& x, const control::QuadrotorModel& m, double t) { return held_flight(x, m, Vec3::Zero(), t); }

Vec3 held_flight(const FilterState& x, const control::QuadrotorModel& m, const Vec3& u, double t) {
  const Response r = response(m, t);
  const double tz = m.vertical_time_constant, lag = tz * (1 - std::exp(-t / tz));
  const double push = kGravity * m.max_tilt * r.h;
  return {x.position.x() + x.velocity.x() * r.a1 + kGravity * x.tilt.x() * r.g2 + push * u.x(),
          x.position.y() + x.velocity.y() * r.a1 + kGravity * x.tilt.y() * r.g2 + push * u.y(),
          x.position.z() + x.velocity.z() * lag + m.max_vertical_speed * u.z() * (t - lag)};
}

Vec3 world_tilt(double roll, double pitch, double yaw) {
  // The same map as command_vector: roll along the right, pitch (nose up) backwards.
  Vec3 t = roll * right_of(yaw) - pitch * forward_of(yaw);
  t.z() = 0;
  return t;
}

double allowed_closing_speed(double room, double tau, double a) {
  if (room <= 0) return kRecoveryRate * room;
  return a * (-tau + std::sqrt(tau * tau + 2 * room / a));
}

Vec3 command_vector(const control::Command& c, double yaw) {
  // The controller's world-frame u: roll along the camera's right, pitch (nose up) backwards.
  Vec3 u = c.roll * right_of(yaw) - c.pitch * forward_of(yaw);
  u.z() = c.vertical_speed;
  return u;
}

control::Command with_vector(control::Command c, const Vec3& u, double yaw) {
  const Vec3 h(u.x(), u.y(), 0);
  c.roll = std::clamp(h.dot(right_of(yaw)), -1.0, 1.0);
  c.pitch = std::clamp(-h.dot(forward_of(yaw)), -1.0, 1.0);
  c.vertical_speed = std::clamp(u.z(), -1.0, 1.0);
  return c;
}

std::vector<Condition> conditions(const FilterState& x, const control::QuadrotorModel& m, double period, double radius,
                                  const std::vector<Hazard>& hazards, const SafetySettings& s) {
  // Velocity the command produces after the autopilot's response time T, from the design model
  // of the controller integrated exactly over T with the command held: per horizontal axis the
  // tilt relaxes from the measured one to max_tilt u with tau, v' = g tilt - drag v; vertically
  // vz relaxes to max_vz u_z with tau_z. Linear in u:
  //   v(T) = e^{-drag T} v + g (I1 - I2) max_tilt u + g I2 tilt_now,
  //   I1 = (1 - e^{-drag T}) / drag,  I2 = (e^{-T/tau} - e^{-drag T}) / (drag - 1/tau).
  // A model with the attitude responding at once (B = g max_tilt T) promises the drone 2.4
  // times the velocity change it gets in T and ignores the tilt it already has: it let a
  // drone leaning into an actor keep leaning (stress contacts, docs/safety.md).
  const double T = m.attitude_time_constant + period, tau = m.attitude_time_constant;
  const double eT = std::exp(-m.drag * T), eA = std::exp(-T / tau);
  const double I1 = m.drag > 1e-9 ? (1 - eT) / m.drag : T;
  const double I2 = std::abs(m.drag - 1 / tau) > 1e-9 ? (eA - eT) / (m.drag - 1 / tau) : T * eT;
  const double kz = 1 - std::exp(-T / m.vertical_time_constant);
  const double bh = kGravity * m.max_tilt * (I1 - I2);
  const Vec3 B(bh, bh, m.max_vertical_speed * kz);
  const Vec3 v0(eT * x.velocity.x() + kGravity * I2 * x.tilt.x(), eT * x.velocity.y() + kGravity * I2 * x.tilt.y(),
                x.velocity.z() * (1 - kz));
  const double brake = s.brake_fraction * kGravity * std::tan(m.max_tilt);
  // One condition per hazard (closest approaches: only those still beyond the response time).
  std::vector<Condition> out;
  std::vector<const Hazard*> from;
  for (const Hazard& h : hazards) {
    if (h.time > 0) {
      // A predicted closest approach t ahead along the coasting path (coasting()), short of
      // radius + margin by `deficit`. Held until then, a command moves the drone off that path
      // by D(t) u: g max_tilt h(t) u horizontally, max_vz (t - tau_z (1 - e^{-t/tau_z})) u_z
      // vertically (response()), and opens the gap by about n . D(t) u. Counting on full
      // acceleration along n right after the response time, without the tilt lag, had drones
      // wait until the way out was gone (stress contacts, docs/safety.md).
      if (h.time - T <= 0) continue;  // the nearest point now already governs
      const double deficit = radius + s.margin + standoff(h, T) - h.gap;
      const auto reach = [&](double t) {  // n . D(t): the held command's displacement along n
        if (t <= 0) return Vec3(Vec3::Zero());
        const double tz = m.vertical_time_constant;
        const double dh = kGravity * m.max_tilt * response(m, t).h;
        const double dz = m.max_vertical_speed * (t - tz * (1 - std::exp(-t / tz)));
        return Vec3(dh * h.normal.x(), dh * h.normal.y(), dz * h.normal.z());
      };
      // The command u held until the full escape u* takes over kEscapeDelay later (linear
      // model: u on [0, t] plus u* - u from the delay on) must still cover the deficit:
      //   n . D(t) u + n . D(t - delay) (u* - u) >= deficit,  u* the best within the limits.
      // While a late escape suffices the controller's command passes; within kEscapeDelay of
      // the approach it becomes the held condition n . D(t) u >= deficit.
      const Vec3 late = reach(h.time - kEscapeDelay);
      out.push_back({reach(h.time) - late, deficit - best_value(late, x.yaw)});
      from.push_back(&h);
      continue;
    }
    // Closing speed now and after T; the gap shrinks by their mean over T before braking starts.
    const double closing_now = -h.normal.dot(x.velocity - h.velocity);
    const double room = h.gap - radius - s.margin - standoff(h, T) - std::max(0.0, closing_now) * T / 2;
    const double c_max = allowed_closing_speed(room, T / 2, brake);
    // -n . (v0 + B u - w) <= c_max   <=>   (B n) . u >= -c_max - n . (v0 - w)
    out.push_back({B.cwiseProduct(h.normal), -c_max - h.normal.dot(v0 - h.velocity)});
    from.push_back(&h);
  }
  // A moving hazard has two ways out: brake against it (its nearest point now) or step out of
  // its line (its closest approach). Where one is out of the drone's reach and the other is
  // not, the reachable one alone is kept: against a crossing hazard faster than the drone,
  // braking means fleeing straight ahead of it and being caught; against a drone flying into a
  // person, the sideways step may come too late while braking does not. Both stay when both
  // or neither can be met (the solver then relaxes them together).
  std::vector<bool> keep(out.size(), true);
  const auto reachable = [&](const Condition& c) { return best_value(c.g, x.yaw) >= c.b - kFeasibilityTol; };
  // The ways over obstacles' tops (Hazard::over) are left out here and considered below.
  std::vector<bool> alternative_dropped(out.size(), false);
  for (size_t i = 0; i < out.size(); ++i)
    if (from[i]->over) alternative_dropped[i] = true, keep[i] = false;
  for (size_t i = 0; i < out.size(); ++i)
    for (size_t j = 0; j < out.size(); ++j) {
      if (alternative_dropped[i] || alternative_dropped[j]) continue;
      const Hazard &hi = *from[i], &hj = *from[j];
      if (i == j || hi.kind != hj.kind || hi.index != hj.index || (hi.time > 0) == (hj.time > 0)) continue;
      if (hi.kind != HazardKind::Obstacle && hi.kind != HazardKind::Drone && hi.kind != HazardKind::Target) continue;
      if (!reachable(out[i]) && reachable(out[j])) keep[i] = false;
      // Neither within reach: the hazard closes faster than the drone can brake and passes
      // nearer than its radius. Fleeing along its track only delays it; out of its line is the
      // one way that can still end outside the radius, so the relaxation works on that one
      // alone (stress seed 2 episode 451: relaxed together, the drone fled ahead and was caught).
      if (!reachable(out[i]) && !reachable(out[j]) && hi.time == 0) keep[i] = false;
    }
  // Over the top of an obstacle (Hazard::over, offered only where the scene leaves room above
  // it) replaces its sideways closest approach when the climb is within reach and either the
  // way out sideways runs into static geometry (Hazard::side_blocked) or no command within the
  // limits meets the conditions with the sideways one while one meets them with the climb.
  // Otherwise the sideways one governs, as before. A prop crossing at a drone hovering near a
  // wall has its sideways way out into the wall: the drone braked against both, was pushed
  // along the wall as the prop came on, and once neither could be met the relaxation chattered
  // the vertical command and it never climbed (stress seed 1 episode 351: 0.145 m inside).
  const auto feasible_with = [&](size_t drop, size_t add) {
    std::vector<Row> rows = limit_rows(x.yaw);
    for (size_t k = 0; k < out.size(); ++k)
      if ((keep[k] && k != drop) || k == add) rows.push_back({out[k].g, out[k].b});
    // A fresh Projector: each call has its own rows. Its reach is the limit box's, as below.
    return Projector(Vec3::Zero(), std::sqrt(3.0) * (1 + 1e-6)).project(rows).has_value();
  };
  for (size_t i = 0; i < out.size(); ++i) {
    if (!from[i]->over || !reachable(out[i])) continue;
    for (size_t j = 0; j < out.size(); ++j) {
      const Hazard& hj = *from[j];
      if (!keep[j] || hj.over || hj.time <= 0 || hj.kind != from[i]->kind || hj.index != from[i]->index) continue;
      if (radius + s.margin - hj.gap <= 0) continue;  // predicted clear of it: nothing to choose
      if (hj.side_blocked || (!feasible_with(out.size(), out.size()) && feasible_with(j, i))) keep[j] = false, keep[i] = true;
    }
  }
  std::vector<Condition> kept;
  for (size_t i = 0; i < out.size(); ++i)
    if (keep[i]) kept.push_back(out[i]);
  return kept;
}

double escape_yaw_rate(const Vec3& g, double yaw, const control::QuadrotorModel& m) {
  const Vec3 r = right_of(yaw), f = forward_of(yaw);
  const double gr = g.dot(r), gf = g.dot(f);
  if (std::hypot(gr, gf) < 1e-9) return 0;  // a vertical condition: the tilt box does not matter
  // g's angle in the body frame (counter-clockwise from the right axis) less the nearest
  // diagonal; turning the body counter-clockwise by e puts g on the diagonal, where
  // |g . right| + |g . forward| (the most the box reaches along g) is largest.
  const double e = std::remainder(std::atan2(gf, gr) - geometry::kPi / 4, geometry::kPi / 2);
  const double rate = std::clamp(e / kYawAlignTime, -m.max_yaw_rate, m.max_yaw_rate);
  return std::clamp(-rate / m.max_yaw_rate, -1.0, 1.0);  // the AR.Drone's sign: > 0 clockwise
}

FilterResult filter_command(const FilterState& x, const control::Command& wanted, const control::QuadrotorModel& m,
                            double period, double radius, const std::vector<Hazard>& hazards, const SafetySettings& s) {
  FilterResult res;
  res.command = wanted;
  const Vec3 u0 = command_vector(wanted, x.yaw);
  const auto all = conditions(x, m, period, radius, hazards, s);
  res.conditions = static_cast<int>(all.size());
  const auto excess = [&](const Vec3& u) {
    double e = 0;
    for (const auto& c : all) e = std::max(e, c.b - c.g.dot(u));
    return e;
  };
  res.worst_before = excess(u0);
  if (all.empty() || res.worst_before <= kFeasibilityTol) return res;
  // The most binding conditions (largest excess at u0) go to the exact solver first; any other
  // one the solution breaks is added and the solve repeated.
  std::vector<size_t> order(all.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return all[a].b - all[a].g.dot(u0) > all[b].b - all[b].g.dot(u0);
  });
  std::vector<size_t> used(order.begin(), order.begin() + std::min(order.size(), kMaxConditions));
  // Relaxed by `relax`, but never below what the controller's own command achieved.
  const auto bound = [&](const Condition& c, double relax) { return std::min(c.b, std::max(c.b - relax, c.g.dot(u0))); };
  const auto rows_at = [&](double relax) {
    std::vector<Row> rows = limit_rows(x.yaw);
    for (size_t i : used) rows.push_back({all[i].g, bound(all[i], relax)});
    return rows;
  };
  // Every u the limit box allows within the tolerance: |roll|, |pitch|, |vertical| <= 1 + tol
  // in orthonormal body axes.
  Projector projector(u0, std::sqrt(3.0) * (1 + 1e-6));
  const auto solve = [&]() -> Vec3 {
    if (auto p = projector.project(rows_at(0))) return *p;
    // Least uniform relaxation that a command within the limits can meet (bisection: the
    // feasible set grows with the relaxation, and u0 meets it at worst_before).
    double lo = 0, hi = res.worst_before;
    Vec3 best = u0;
    for (int it = 0; it < 30 && hi - lo > 1e-4; ++it) {
      const double mid = 0.5 * (lo + hi);
      if (auto p = projector.project(rows_at(mid))) best = *p, hi = mid;
      else lo = mid;
    }
    // At the least relaxation the feasible set is a sliver, and the projection onto it is
    // decided by whatever tiny component the binding rows have: a closest approach's normal
    // with a z of 1e-4 flipped the vertical command between -1 and +1 every step and a drone
    // that was climbing out over a prop never climbed (stress seed 6 episode 491). A little
    // more room lets the directions the binding rows hardly depend on keep the controller's.
    // Only the rows that make the sliver (tight at the least relaxation) get the room; the
    // others keep their bound, so no condition that could be met is given up for it.
    const double settled = std::min(res.worst_before, hi + std::max(kRelaxSlack, kRelaxShare * hi));
    std::vector<Row> rows = rows_at(hi);
    const size_t first = rows.size() - used.size();
    for (size_t k = 0; k < used.size(); ++k) {
      Row& r = rows[first + k];
      if (r.g.dot(best) - r.b < kTightRow) r.b = bound(all[used[k]], settled);
    }
    if (auto p = projector.project(rows)) best = *p;
    return best;
  };
  Vec3 sol = solve();
  for (size_t round = 0; round < all.size() && used.size() < all.size(); ++round) {
    bool added = false;
    for (size_t i = 0; i < all.size(); ++i)
      if (std::find(used.begin(), used.end(), i) == used.end() && all[i].g.dot(sol) < bound(all[i], res.worst_before) - kFeasibilityTol) {
        used.push_back(i);
        added = true;
      }
    if (!added) break;
    sol = solve();
  }
  std::optional<Vec3> u = sol;
  res.command = with_vector(wanted, *u, x.yaw);
  res.command.yaw_rate = escape_yaw_rate(all[order[0]].g, x.yaw, m);
  res.changed = (*u - u0).norm() > 1e-12 || res.command.yaw_rate != wanted.yaw_rate;
  res.worst_excess = excess(command_vector(res.command, x.yaw));
  const auto& work = projector.stats();
  res.projections = static_cast<int>(work.projections);
  res.certified_infeasible = static_cast<int>(work.certified_infeasible);
  res.enumerated = static_cast<int>(work.enumerated);
  res.candidates = static_cast<int>(work.candidates);
  return res;
}

}  // namespace dronecine::safety
