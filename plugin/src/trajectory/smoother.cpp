#include "trajectory/smoother.hpp"

#include <coin/IpIpoptApplication.hpp>
#include <coin/IpSolveStatistics.hpp>
#include <coin/IpTNLP.hpp>

#include <algorithm>
#include <cmath>

#include "common/error.hpp"
#include "trajectory/disk_qcqp.hpp"
#include "trajectory/jerk_problem.hpp"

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
// Constraint violation accepted from either solver before the final projection (m^2, as
// the disk constraint u^2 + w^2 <= r^2); Ipopt's constr_viol_tol.
constexpr double kFeasibilityTolerance = 1e-9;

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

std::vector<PortalDisk> free_disks(int n, const std::vector<Portal>& portals) {
  std::vector<PortalDisk> disks;
  for (int i = 1; i < n && !portals.empty(); ++i) {
    const Portal& portal = portals[static_cast<size_t>(i)];
    if (portal.radius <= kMinFreeRadius) continue;
    PortalDisk d{i, portal.centre, {}, {}, portal.radius, -1};
    plane_basis(portal.normal, d.e1, d.e2);
    disks.push_back(d);
  }
  return disks;
}

// The problem both solvers see: the jerk problem with its objective scaled so the solvers'
// tolerances mean the same for any scene size, and where it starts.
struct Problem {
  JerkProblem jerk;
  double scale = 1;
  Eigen::VectorXd x0;  // the C4 curve through the planner's key points
};

Problem build_problem(const KeyMatrix& inputs, const std::vector<double>& durations, StartState start,
                      std::vector<PortalDisk> disks, const PiecewiseQuintic& through_planner_points) {
  Problem p;
  p.jerk = build_jerk_problem(inputs, durations, start, std::move(disks));
  p.x0 = p.jerk.variables(through_planner_points, inputs);
  double rmax = 0;
  for (const auto& d : p.jerk.disks) rmax = std::max(rmax, d.radius);
  double amax = 0;
  for (int k = 0; k < p.jerk.A.outerSize(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(p.jerk.A, k); it; ++it) amax = std::max(amax, std::abs(it.value()));
  p.scale = 1.0 / std::max({amax * rmax * rmax, std::abs(p.jerk.objective(p.x0)), 1e-12});
  return p;
}

// Moves every free point back inside its disk (the solvers satisfy constraints to a tolerance).
void project(const JerkProblem& p, Eigen::VectorXd& x) {
  for (const auto& d : p.disks) {
    const double r2 = x(d.var) * x(d.var) + x(d.var + 1) * x(d.var + 1);
    if (r2 > d.radius * d.radius) {
      const double s = d.radius / std::sqrt(r2);
      x(d.var) *= s;
      x(d.var + 1) *= s;
    }
  }
}

class PortalNlp : public Ipopt::TNLP {
 public:
  explicit PortalNlp(const Problem& p) : p_(p), n_(p.jerk.size()), disk_of_var_(static_cast<size_t>(n_), -1) {
    for (size_t d = 0; d < p.jerk.disks.size(); ++d) {
      disk_of_var_[static_cast<size_t>(p.jerk.disks[d].var)] = static_cast<int>(d);
      disk_of_var_[static_cast<size_t>(p.jerk.disks[d].var + 1)] = static_cast<int>(d);
    }
    // The lower triangle of the banded Hessian: this is what MUMPS factorises.
    const auto& A = p.jerk.A;
    for (int k = 0; k < A.outerSize(); ++k)
      for (Eigen::SparseMatrix<double>::InnerIterator it(A, k); it; ++it)
        if (it.row() >= it.col()) lower_.push_back({static_cast<int>(it.row()), static_cast<int>(it.col()), it.value()});
  }

  Eigen::VectorXd solution;
  bool has_solution = false;

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac, Ipopt::Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = n_;
    m = static_cast<int>(p_.jerk.disks.size());
    nnz_jac = 2 * m;
    nnz_h = static_cast<int>(lower_.size());
    style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* xl, Ipopt::Number* xu, Ipopt::Index m, Ipopt::Number* gl,
                       Ipopt::Number* gu) override {
    for (int i = 0; i < n; ++i) xl[i] = -2e19, xu[i] = 2e19;
    for (int j = 0; j < m; ++j) {
      const double r = p_.jerk.disks[static_cast<size_t>(j)].radius;
      gl[j] = -2e19;
      gu[j] = r * r;
    }
    return true;
  }

  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool, Ipopt::Number*, Ipopt::Number*,
                          Ipopt::Index, bool, Ipopt::Number*) override {
    if (init_x)
      for (int i = 0; i < n; ++i) x[i] = p_.x0(i);
    return true;
  }

  bool eval_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number& f) override {
    f = p_.scale * p_.jerk.objective(map(x, n));
    return std::isfinite(f);
  }

  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number* g) override {
    Eigen::Map<Eigen::VectorXd>(g, n) = 2 * p_.scale * (p_.jerk.A * map(x, n) + p_.jerk.b);
    return true;
  }

  bool eval_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index m, Ipopt::Number* g) override {
    for (int j = 0; j < m; ++j) {
      const int u = p_.jerk.disks[static_cast<size_t>(j)].var;
      g[j] = x[u] * x[u] + x[u + 1] * x[u + 1];
    }
    return true;
  }

  bool eval_jac_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index m, Ipopt::Index, Ipopt::Index* rows,
                  Ipopt::Index* cols, Ipopt::Number* values) override {
    for (int j = 0; j < m; ++j)
      for (int k = 0; k < 2; ++k) {
        const int u = p_.jerk.disks[static_cast<size_t>(j)].var + k;
        if (values) values[2 * j + k] = 2 * x[u];
        else rows[2 * j + k] = j, cols[2 * j + k] = u;
      }
    return true;
  }

  bool eval_h(Ipopt::Index, const Ipopt::Number*, bool, Ipopt::Number obj_factor, Ipopt::Index,
              const Ipopt::Number* lambda, bool, Ipopt::Index, Ipopt::Index* rows, Ipopt::Index* cols,
              Ipopt::Number* values) override {
    for (size_t k = 0; k < lower_.size(); ++k) {
      const Entry& e = lower_[k];
      if (!values) {
        rows[k] = e.row, cols[k] = e.col;
        continue;
      }
      const int d = e.row == e.col ? disk_of_var_[static_cast<size_t>(e.row)] : -1;
      values[k] = obj_factor * 2 * p_.scale * e.value + (d >= 0 ? 2 * lambda[d] : 0.0);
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
  struct Entry {
    int row, col;
    double value;
  };
  static Eigen::VectorXd map(const Ipopt::Number* x, Ipopt::Index n) {
    return Eigen::Map<const Eigen::VectorXd>(x, n);
  }
  const Problem& p_;
  int n_;
  std::vector<int> disk_of_var_;
  std::vector<Entry> lower_;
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
    opts->SetNumericValue("constr_viol_tol", kFeasibilityTolerance);
    // Monotone (Fiacco-McCormick) barrier: on these small convex problems it needs about
    // as many iterations as the adaptive strategy without its costly quality-function oracle.
    opts->SetStringValue("mu_strategy", "monotone");
    // The Hessian is exact (eval_h), so no quasi-Newton. It is not constant (the disks'
    // curvature enters it times their multipliers), so `hessian_constant` does not hold.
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
  SolveOutcome out{p.x0, SmoothStatus::SolverFailed, "", 0};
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

SolveOutcome solve_interior_point(const Problem& p, const SmoothSettings& s) {
  DiskQcqp q;
  q.P = 2 * p.scale * p.jerk.A;
  q.q = 2 * p.scale * p.jerk.b;
  for (const auto& d : p.jerk.disks) q.var.push_back(d.var), q.radius.push_back(d.radius);
  const DiskQcqpResult r = solve_disk_qcqp(q, p.x0, s.max_iterations, s.tolerance, kFeasibilityTolerance);
  SolveOutcome out{r.x, SmoothStatus::SolverFailed, "", r.iterations};
  switch (r.status) {
    case DiskQcqpResult::Status::Converged: out.status = SmoothStatus::Optimal, out.message = "converged"; break;
    case DiskQcqpResult::Status::IterationLimit:
      out.status = SmoothStatus::Approximate, out.message = "iteration limit";
      break;
    case DiskQcqpResult::Status::Failed: out.z = p.x0, out.message = "interior point: factorisation failed"; break;
  }
  if (!out.z.allFinite()) out.z = p.x0, out.status = SmoothStatus::SolverFailed, out.message = "interior point: not finite";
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
  const C4System system(r.allocated_times, C4System::Energy::Skip, start);
  const PiecewiseQuintic interpolating = system.interpolate(keys);
  r.jerk_interpolating = interpolating.jerk_integral();
  KeyMatrix inputs = keys;
  r.jerk_optimised = r.jerk_interpolating;

  std::vector<PortalDisk> disks = free_disks(n, portals);
  if (s.optimise && !disks.empty()) {
    const Problem problem = build_problem(keys, r.allocated_times, start, std::move(disks), interpolating);
    SolveOutcome o = s.solver == SmoothSolver::Ipopt ? solve_ipopt(problem, s) : solve_interior_point(problem, s);
    project(problem.jerk, o.z);
    r.status = o.status;
    r.solver_message = o.message;
    r.iterations = o.iterations;
    // The C4 curve through the optimised key points (the solvers' joint derivatives are only
    // as C4 as their tolerance); whatever the solver did, never worse than where it started.
    const KeyMatrix candidate = problem.jerk.keys(keys, o.z);
    const double J = system.interpolate(candidate).jerk_integral();
    if (std::isfinite(J) && J <= r.jerk_interpolating) {
      inputs = candidate;
      r.jerk_optimised = J;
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
