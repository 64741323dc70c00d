#include "trajectory/smoother.hpp"

#include <coin/IpIpoptApplication.hpp>
#include <coin/IpSolveStatistics.hpp>
#include <coin/IpTNLP.hpp>

#include <algorithm>
#include <cmath>

#include "common/error.hpp"

namespace dronecine::trajectory {

const char* to_string(SmoothStatus s) {
  switch (s) {
    case SmoothStatus::Optimal: return "optimal";
    case SmoothStatus::Approximate: return "approximate";
    case SmoothStatus::SolverFailed: return "solver failed";
    case SmoothStatus::NotOptimised: return "not optimised";
  }
  return "unknown";
}

double portal_tolerance(const Portal& p) { return 1e-6 * (1.0 + p.centre.norm() + p.radius); }

namespace {

// Portals smaller than this pin their key point: a zero-radius disk constraint has no
// interior, which interior-point methods handle badly.
constexpr double kMinFreeRadius = 1e-9;

struct FreePoint {
  int key;        // index of the key point
  Vec3 centre, e1, e2;
  double radius;
};

// The QCQP in the free coordinates z: J(z) = z^T A z + 2 b^T z + c.
struct Problem {
  std::vector<FreePoint> free;
  Eigen::MatrixXd A;
  Eigen::VectorXd b;
  double c = 0;
  Eigen::VectorXd z0;
  double scale = 1;  // objective scaling so Ipopt's tolerances mean the same for any scene size

  double objective(const Eigen::VectorXd& z) const { return z.dot(A * z) + 2 * b.dot(z) + c; }
};

void plane_basis(const Vec3& n, Vec3& e1, Vec3& e2) {
  const Vec3 u = n.normalized();
  const Vec3 helper = std::abs(u.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  e1 = u.cross(helper).normalized();
  e2 = u.cross(e1);
}

KeyMatrix to_matrix(const std::vector<Vec3>& keys) {
  KeyMatrix K(static_cast<Eigen::Index>(keys.size()), 3);
  for (size_t i = 0; i < keys.size(); ++i) K.row(static_cast<Eigen::Index>(i)) = keys[i].transpose();
  return K;
}

// Key points for the free coordinates z: the fixed ones stay, the free ones move in their plane.
KeyMatrix keys_from(const Problem& p, const KeyMatrix& base, const Eigen::VectorXd& z) {
  KeyMatrix K = base;
  for (size_t j = 0; j < p.free.size(); ++j) {
    const auto& f = p.free[j];
    K.row(f.key) = (f.centre + z(2 * j) * f.e1 + z(2 * j + 1) * f.e2).transpose();
  }
  return K;
}

// keys: the C4System's inputs (key points, then the start state if given); n segments.
Problem build_problem(const KeyMatrix& keys, int n, const std::vector<Portal>& portals, const Eigen::MatrixXd& Q) {
  Problem p;
  const int rows = static_cast<int>(keys.rows());
  for (int i = 1; i < n && !portals.empty(); ++i) {
    const Portal& portal = portals[static_cast<size_t>(i)];
    if (portal.radius <= kMinFreeRadius) continue;
    FreePoint f{i, portal.centre, {}, {}, portal.radius};
    plane_basis(portal.normal, f.e1, f.e2);
    p.free.push_back(f);
  }
  const int m = static_cast<int>(p.free.size());
  // k_a = base_a + E_a z with base the key points where free ones sit at their centre.
  KeyMatrix base = keys;
  for (const auto& f : p.free) base.row(f.key) = f.centre.transpose();
  Eigen::MatrixXd E = Eigen::MatrixXd::Zero(3 * rows, 2 * m);  // axis-major stacking
  for (int j = 0; j < m; ++j)
    for (int a = 0; a < 3; ++a) {
      E(a * rows + p.free[static_cast<size_t>(j)].key, 2 * j) = p.free[static_cast<size_t>(j)].e1(a);
      E(a * rows + p.free[static_cast<size_t>(j)].key, 2 * j + 1) = p.free[static_cast<size_t>(j)].e2(a);
    }
  p.A = Eigen::MatrixXd::Zero(2 * m, 2 * m);
  p.b = Eigen::VectorXd::Zero(2 * m);
  for (int a = 0; a < 3; ++a) {
    const Eigen::VectorXd qa = Q * base.col(a);
    p.c += base.col(a).dot(qa);
    if (m == 0) continue;  // no free key point: E has no columns, and a block of it no data
    const auto Ea = E.middleRows(a * rows, rows);
    p.A.noalias() += Ea.transpose() * Q * Ea;
    p.b.noalias() += Ea.transpose() * qa;
  }
  p.A = 0.5 * (p.A + p.A.transpose()).eval();
  p.z0 = Eigen::VectorXd::Zero(2 * m);
  double rmax = 0;
  for (int j = 0; j < m; ++j) {
    const auto& f = p.free[static_cast<size_t>(j)];
    const Vec3 d = keys.row(f.key).transpose() - f.centre;
    p.z0(2 * j) = d.dot(f.e1);
    p.z0(2 * j + 1) = d.dot(f.e2);
    rmax = std::max(rmax, f.radius);
  }
  const double curvature = m > 0 ? p.A.cwiseAbs().maxCoeff() * rmax * rmax : 0.0;
  p.scale = 1.0 / std::max({curvature, std::abs(p.objective(p.z0)), 1e-12});
  return p;
}

// Moves every free point back inside its disk (Ipopt satisfies constraints to a tolerance).
void project(const Problem& p, Eigen::VectorXd& z) {
  for (size_t j = 0; j < p.free.size(); ++j) {
    const double r2 = z(2 * j) * z(2 * j) + z(2 * j + 1) * z(2 * j + 1);
    const double r = p.free[j].radius;
    if (r2 > r * r) {
      const double s = r / std::sqrt(r2);
      z(2 * j) *= s;
      z(2 * j + 1) *= s;
    }
  }
}

class PortalNlp : public Ipopt::TNLP {
 public:
  explicit PortalNlp(const Problem& p) : p_(p), n_(static_cast<int>(p.z0.size())) {}

  Eigen::VectorXd solution;
  bool has_solution = false;

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac, Ipopt::Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = n_;
    m = n_ / 2;
    nnz_jac = n_;
    nnz_h = n_ * (n_ + 1) / 2;  // the objective couples every pair of key points
    style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* xl, Ipopt::Number* xu, Ipopt::Index m, Ipopt::Number* gl,
                       Ipopt::Number* gu) override {
    for (int i = 0; i < n; ++i) xl[i] = -2e19, xu[i] = 2e19;
    for (int j = 0; j < m; ++j) {
      const double r = p_.free[static_cast<size_t>(j)].radius;
      gl[j] = -2e19;
      gu[j] = r * r;
    }
    return true;
  }

  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool, Ipopt::Number*, Ipopt::Number*,
                          Ipopt::Index, bool, Ipopt::Number*) override {
    if (init_x)
      for (int i = 0; i < n; ++i) x[i] = p_.z0(i);
    return true;
  }

  bool eval_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number& f) override {
    f = p_.scale * p_.objective(map(x, n));
    return std::isfinite(f);
  }

  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number* g) override {
    Eigen::Map<Eigen::VectorXd>(g, n) = 2 * p_.scale * (p_.A * map(x, n) + p_.b);
    return true;
  }

  bool eval_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index m, Ipopt::Number* g) override {
    for (int j = 0; j < m; ++j) g[j] = x[2 * j] * x[2 * j] + x[2 * j + 1] * x[2 * j + 1];
    return true;
  }

  bool eval_jac_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index m, Ipopt::Index, Ipopt::Index* rows,
                  Ipopt::Index* cols, Ipopt::Number* values) override {
    for (int j = 0; j < m; ++j)
      for (int k = 0; k < 2; ++k) {
        if (values) values[2 * j + k] = 2 * x[2 * j + k];
        else rows[2 * j + k] = j, cols[2 * j + k] = 2 * j + k;
      }
    return true;
  }

  bool eval_h(Ipopt::Index n, const Ipopt::Number*, bool, Ipopt::Number obj_factor, Ipopt::Index,
              const Ipopt::Number* lambda, bool, Ipopt::Index, Ipopt::Index* rows, Ipopt::Index* cols,
              Ipopt::Number* values) override {
    int k = 0;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j <= i; ++j, ++k) {
        if (!values) {
          rows[k] = i, cols[k] = j;
          continue;
        }
        values[k] = obj_factor * 2 * p_.scale * p_.A(i, j) + (i == j ? 2 * lambda[i / 2] : 0.0);
      }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn, Ipopt::Index n, const Ipopt::Number* x, const Ipopt::Number*,
                         const Ipopt::Number*, Ipopt::Index, const Ipopt::Number*, const Ipopt::Number*,
                         Ipopt::Number, const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    solution = map(x, n);
    has_solution = solution.allFinite();
  }

 private:
  static Eigen::VectorXd map(const Ipopt::Number* x, Ipopt::Index n) {
    return Eigen::Map<const Eigen::VectorXd>(x, n);
  }
  const Problem& p_;
  int n_;
};

struct SolveOutcome {
  Eigen::VectorXd z;
  SmoothStatus status;
  std::string message;
  int iterations = 0;
};

const char* ipopt_status_name(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded: return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level: return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected: return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates: return "Diverging_Iterates";
    case Ipopt::Maximum_Iterations_Exceeded: return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed: return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation: return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded: return "Maximum_CpuTime_Exceeded";
    case Ipopt::Invalid_Number_Detected: return "Invalid_Number_Detected";
    default: return "Ipopt error";
  }
}

// Building an IpoptApplication registers and parses several hundred options, which costs
// more than solving a 40-portal problem; each thread keeps one and re-sets the options that
// vary per call. Thread-local because a context is used by one thread at a time but
// different contexts may run on different threads.
Ipopt::IpoptApplication* ipopt_app() {
  thread_local Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
  thread_local bool ready = false;
  if (!ready) {
    app = IpoptApplicationFactory();
    auto opts = app->Options();
    opts->SetIntegerValue("print_level", 0);
    opts->SetStringValue("sb", "yes");
    opts->SetNumericValue("constr_viol_tol", 1e-9);
    // Monotone (Fiacco-McCormick) barrier: on these small convex problems it needs about
    // as many iterations as the adaptive strategy without its costly quality-function oracle.
    opts->SetStringValue("mu_strategy", "monotone");
    // The Hessian is exact (eval_h), so no quasi-Newton.
    opts->SetStringValue("hessian_approximation", "exact");
    // MUMPS by default reserves ten times its workspace estimate; for these small KKT systems
    // touching that memory costs more than the factorisation (Ipopt grows it if ever needed).
    opts->SetIntegerValue("mumps_mem_percent", 10);
    // No options file: results must not depend on the working directory.
    if (app->Initialize("") != Ipopt::Solve_Succeeded) return nullptr;
    ready = true;
  }
  return Ipopt::GetRawPtr(app);
}

SolveOutcome solve_ipopt(const Problem& p, const SmoothSettings& s) {
  Ipopt::SmartPtr<PortalNlp> nlp = new PortalNlp(p);
  SolveOutcome out{p.z0, SmoothStatus::SolverFailed, "", 0};
  Ipopt::IpoptApplication* app = ipopt_app();
  if (!app) {
    out.message = "Ipopt initialisation failed";
    return out;
  }
  app->Options()->SetIntegerValue("max_iter", s.max_iterations);
  app->Options()->SetNumericValue("tol", s.tolerance);
  const auto status = app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(nlp)));
  out.message = ipopt_status_name(status);
  if (auto stats = app->Statistics(); Ipopt::IsValid(stats)) out.iterations = stats->IterationCount();
  if (!nlp->has_solution) return out;
  if (status == Ipopt::Solve_Succeeded) out.status = SmoothStatus::Optimal;
  else if (status == Ipopt::Solved_To_Acceptable_Level || status == Ipopt::Maximum_Iterations_Exceeded ||
           status == Ipopt::Search_Direction_Becomes_Too_Small || status == Ipopt::Maximum_CpuTime_Exceeded)
    out.status = SmoothStatus::Approximate;
  out.z = nlp->solution;
  return out;
}

}  // namespace

void validate(const std::vector<Vec3>& keys, const std::vector<Portal>& portals, const SmoothSettings& s) {
  if (keys.size() < 2) fail(Status::InvalidArgument, "a trajectory needs at least 2 key points, got ", keys.size());
  if (!portals.empty() && portals.size() != keys.size())
    fail(Status::InvalidArgument, "portals must be empty or one per key point: ", portals.size(), " for ", keys.size());
  for (size_t i = 0; i < keys.size(); ++i)
    if (!geometry::finite(keys[i])) fail(Status::InvalidArgument, "key point ", i, " is not finite");
  const auto positive = [](double v, const char* name) {
    if (!(v > 0 && std::isfinite(v))) fail(Status::InvalidArgument, name, " must be > 0, got ", v);
  };
  positive(s.limits.max_speed, "max_speed");
  positive(s.limits.max_acceleration, "max_acceleration");
  positive(s.times.nominal_speed, "nominal_speed");
  positive(s.times.min_segment_time, "min_segment_time");
  positive(s.tolerance, "tolerance");
  if (!geometry::finite(s.start_velocity)) fail(Status::InvalidArgument, "start_velocity is not finite");
  if (!geometry::finite(s.start_acceleration)) fail(Status::InvalidArgument, "start_acceleration is not finite");
  // Within the limits, or no re-timing could bring the curve within them.
  if (s.start_velocity.norm() > s.limits.max_speed)
    fail(Status::InvalidArgument, "start_velocity is ", s.start_velocity.norm(), " m/s, above max_speed ", s.limits.max_speed);
  if (s.start_acceleration.norm() > s.limits.max_acceleration)
    fail(Status::InvalidArgument, "start_acceleration is ", s.start_acceleration.norm(), " m/s^2, above max_acceleration ",
         s.limits.max_acceleration);
  if (s.max_iterations < 1 || s.max_iterations > 100000)
    fail(Status::InvalidArgument, "max_iterations must be within 1..100000, got ", s.max_iterations);
  for (size_t i = 1; i + 1 < portals.size(); ++i) {
    const Portal& p = portals[i];
    if (!geometry::finite(p.centre) || !geometry::finite(p.normal) || !(p.normal.norm() > 0))
      fail(Status::InvalidArgument, "portal ", i, " needs a finite centre and a non-zero finite normal");
    if (!(p.radius >= 0 && std::isfinite(p.radius)))
      fail(Status::InvalidArgument, "portal ", i, " radius must be >= 0, got ", p.radius);
    const Vec3 d = keys[i] - p.centre;
    const double off_plane = std::abs(d.dot(p.normal.normalized()));
    const double radial = (d - d.dot(p.normal.normalized()) * p.normal.normalized()).norm();
    const double tol = portal_tolerance(p);
    if (off_plane > tol) fail(Status::InvalidArgument, "key point ", i, " is ", off_plane, " m off its portal's plane");
    if (radial > p.radius + tol)
      fail(Status::InvalidArgument, "key point ", i, " is ", radial, " m from its portal's centre, radius ", p.radius);
  }
}

SmoothResult smooth(const std::vector<Vec3>& key_points, const std::vector<Portal>& portals, const SmoothSettings& s) {
  validate(key_points, portals, s);
  const KeyMatrix positions = to_matrix(key_points);
  const bool given = !s.start_velocity.isZero(0) || !s.start_acceleration.isZero(0);
  const StartState start = given ? StartState::Given : StartState::AtRest;
  const KeyMatrix keys = given ? with_start_state(positions, s.start_velocity, s.start_acceleration) : positions;
  const int n = static_cast<int>(positions.rows()) - 1;
  SmoothResult r;
  r.allocated_times = allocate_times(positions, s.times, s.limits, start);
  const C4System system(r.allocated_times, C4System::Energy::Compute, start);
  r.jerk_interpolating = system.jerk_integral(keys);
  KeyMatrix inputs = keys;
  r.jerk_optimised = r.jerk_interpolating;

  const Problem problem = build_problem(keys, n, portals, system.energy());
  if (s.optimise && !problem.free.empty()) {
    SolveOutcome o = solve_ipopt(problem, s);
    project(problem, o.z);
    const double J = problem.objective(o.z);
    r.status = o.status;
    r.solver_message = o.message;
    r.iterations = o.iterations;
    // Whatever Ipopt did, never return something worse than where it started.
    if (std::isfinite(J) && J <= problem.objective(problem.z0)) {
      inputs = keys_from(problem, keys, o.z);
      r.jerk_optimised = system.jerk_integral(inputs);
    }
  }
  r.keys = inputs.topRows(n + 1);
  RetimeResult rt = retime(inputs, r.allocated_times, s.limits, start);
  r.curve = std::move(rt.curve);
  r.retimed = rt.retimed;
  r.slowdown = rt.slowdown;
  r.peak = rt.peak;
  return r;
}

}  // namespace dronecine::trajectory
