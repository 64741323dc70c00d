#include "safety/safety_filter.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>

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
// projection onto the affine hull of at most 3 active rows, so every such set is tried and the
// nearest feasible candidate wins. nullopt when the set is empty.
//
// One Projector serves every projection of one filter_command call: the same u0 and the same
// rows (by index) each time, only the bounds b move with the relaxation and rows are appended
// when the solution breaks a condition left out. The bisection asked for up to 30 projections
// over C(n, <= 3) row sets (about 700 for 16 rows), each factorising its 3 x 3 system afresh
// and allocating as it went: the 2.2-2.4 ms steps of a drone near the actors. Here each row
// set's factorisation is made once, and its candidate is solved again only when its own
// bounds changed. The arithmetic is the one it was (the same Eigen expressions on the same
// inputs), and the candidates are tried in the same order with the same test, so the answer
// is the same bit for bit (tests/safety/safety_filter_test.cpp compares with the old code).
class Projector {
 public:
  explicit Projector(const Vec3& u0) : u0_(u0) {}

  std::optional<Vec3> project(const std::vector<Row>& rows) {
    if (feasible(rows, u0_)) return u0_;
    adopt(rows);
    std::optional<Vec3> best;
    double best_d = INFINITY;
    const size_t n = rows.size();
    const auto consider = [&](size_t i, size_t j, size_t l, int k) {
      Candidate& c = candidate(i, j, l, k);
      if (!c.independent) return;
      const size_t idx[3] = {i, j, l};
      bool same = c.solved;
      for (int r = 0; r < k && same; ++r) same = rows[idx[r]].b == c.b[r];
      if (!same) {
        Eigen::VectorXd b(k);
        for (int r = 0; r < k; ++r) b[r] = c.b[r] = rows[idx[r]].b;
        const Eigen::VectorXd lambda = c.lu.solve(b - c.A * u0_);
        c.u = u0_ + c.A.transpose() * lambda;
        c.d = (c.u - u0_).squaredNorm();
        c.solved = true;
      }
      if (c.d < best_d && feasible(rows, c.u)) best_d = c.d, best = c.u;
    };
    for (size_t i = 0; i < n; ++i) {
      consider(i, 0, 0, 1);
      for (size_t j = i + 1; j < n; ++j) {
        consider(i, j, 0, 2);
        for (size_t l = j + 1; l < n; ++l) consider(i, j, l, 3);
      }
    }
    return best;
  }

 private:
  struct Candidate {
    bool factored = false, independent = false, solved = false;
    Eigen::MatrixXd A;
    Eigen::FullPivLU<Eigen::MatrixXd> lu;
    double b[3] = {0, 0, 0};  // the bounds u was solved for
    Vec3 u = Vec3::Zero();
    double d = 0;
  };

  // The row directions seen so far; a call whose rows disagree with them (not the filter's
  // use) starts afresh, so a cached factorisation always belongs to the rows it is used with.
  void adopt(const std::vector<Row>& rows) {
    bool same = rows.size() >= g_.size();
    for (size_t i = 0; i < g_.size() && same; ++i) same = rows[i].g == g_[i];
    if (!same) {
      g_.clear();
      cache_.clear();
    }
    for (size_t i = g_.size(); i < rows.size(); ++i) g_.push_back(rows[i].g);
    if (rows.size() > stride_) {
      // Re-key: (i, j, l) -> i * stride^2 + j * stride + l with room for the rows to come.
      const size_t old = stride_;
      stride_ = std::max<size_t>(rows.size(), 2 * std::max<size_t>(old, 8));
      std::vector<std::unique_ptr<Candidate>> next(stride_ * stride_ * stride_);
      for (size_t key = 0; key < cache_.size(); ++key)
        if (cache_[key]) {
          const size_t i = key / (old * old), j = key / old % old, l = key % old;
          next[(i * stride_ + j) * stride_ + l] = std::move(cache_[key]);
        }
      cache_ = std::move(next);
    }
  }

  Candidate& candidate(size_t i, size_t j, size_t l, int k) {
    auto& slot = cache_[(i * stride_ + j) * stride_ + l];
    if (!slot) slot = std::make_unique<Candidate>();
    Candidate& c = *slot;
    if (!c.factored) {
      const size_t idx[3] = {i, j, l};
      c.A.resize(k, 3);
      for (int r = 0; r < k; ++r) c.A.row(r) = g_[idx[r]].transpose();
      const Eigen::MatrixXd AAt = c.A * c.A.transpose();
      c.lu.compute(AAt);
      c.independent = c.lu.rank() >= k;
      c.factored = true;
    }
    return c;
  }

  Vec3 u0_;
  std::vector<Vec3> g_;
  size_t stride_ = 0;
  std::vector<std::unique_ptr<Candidate>> cache_;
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

Vec3 coasting(const FilterState& x, const control::QuadrotorModel& m, double t) {
  const Response r = response(m, t);
  const double tz = m.vertical_time_constant;
  return {x.position.x() + x.velocity.x() * r.a1 + kGravity * x.tilt.x() * r.g2,
          x.position.y() + x.velocity.y() * r.a1 + kGravity * x.tilt.y() * r.g2,
          x.position.z() + x.velocity.z() * tz * (1 - std::exp(-t / tz))};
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
  for (size_t i = 0; i < out.size(); ++i)
    for (size_t j = 0; j < out.size(); ++j) {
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
  Projector projector(u0);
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
  return res;
}

}  // namespace dronecine::safety
