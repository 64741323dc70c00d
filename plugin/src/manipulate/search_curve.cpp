#include "manipulate/search_curve.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/error.hpp"

namespace dronecine::manipulate {

namespace {

constexpr double kPi = geometry::kPi;
// Shape of the apex ellipses when neither floor nor ceiling cuts the surface: the axes of the
// (|theta|, phi) quarter they live in.
constexpr double kDefaultA = 0.5, kDefaultB = 1.0;
// A start this close to the ellipse centre (straight above or below the targets' midpoint)
// has no ellipse through it: the curve falls back to the external-view lines.
constexpr double kMinEllipseScale = 1e-6;
// Costs closer than this to the minimum count as ties (costs are squared radians).
constexpr double kTieCost = 1e-14;
// Resolution of the valid-interval boundary search on the curve parameter.
constexpr double kBoundaryTol = 1e-9;

bool valid_point(const PhiTheta& p, geometry::Vec2 interval) {
  const double a = std::abs(p.theta);
  return p.phi >= -1 - 1e-12 && p.phi <= 1 + 1e-12 && a >= interval.x() - 1e-12 && a <= interval.y() + 1e-12;
}

// Largest connected parameter interval around t0 inside [0, pi] where the curve stays valid.
geometry::Vec2 valid_range(const CurveSegment& s, double t0, geometry::Vec2 interval) {
  auto ok = [&](double t) { return valid_point(s.at(t), interval); };
  auto edge = [&](double dir) {
    const double limit = dir > 0 ? kPi : 0.0;
    constexpr int kSteps = 128;
    double inside = t0;
    for (int i = 1; i <= kSteps; ++i) {
      const double t = t0 + (limit - t0) * i / kSteps;
      if (!ok(t)) {
        double a = inside, b = t;
        while (std::abs(b - a) > kBoundaryTol) {
          const double m = 0.5 * (a + b);
          (ok(m) ? a : b) = m;
        }
        return a;
      }
      inside = t;
    }
    return limit;
  };
  return {edge(-1), edge(+1)};
}

ForbiddenEllipse shape_or_default(const ForbiddenEllipse& e) {
  if (e.a_theta > 1e-9 && e.a_phi > 1e-9) return e;
  return {kDefaultA, kDefaultB};
}

SearchCurve external_curve(ControlSpace space, double phi0, double theta0) {
  SearchCurve c;
  c.space = space;
  c.t0 = phi0;
  const double side = theta0 < 0 ? -1.0 : 1.0;
  for (double s : {side, -side}) {
    CurveSegment seg;
    seg.line = true;
    seg.side = s;
    seg.theta0 = std::abs(theta0);
    seg.lo = -1;
    seg.hi = 1;
    c.segments.push_back(seg);
  }
  return c;
}

// How far the start is from the external behaviour: 0 at the external boundary, 1 at apex.
double blend_weight(ControlSpace s, double a) {
  switch (s) {
    case ControlSpace::ExternalApexB: return std::clamp((a - 0.125) / 0.25, 0.0, 1.0);
    case ControlSpace::ExternalApexA: return std::clamp((0.875 - a) / 0.25, 0.0, 1.0);
    case ControlSpace::Apex: return 1.0;
    default: return 0.0;
  }
}

}  // namespace

ControlSpace control_space_of(double theta) {
  return static_cast<ControlSpace>(static_cast<int>(toric::region_of(theta)));
}

geometry::Vec2 control_interval(ControlSpace s) {
  switch (s) {
    case ControlSpace::ExternalB: return {0.0, 0.125};
    case ControlSpace::ExternalApexB: return {0.125, 0.375};
    case ControlSpace::Apex: return {0.125, 0.875};
    case ControlSpace::ExternalApexA: return {0.625, 0.875};
    case ControlSpace::ExternalA: return {0.875, 1.0};
  }
  fail(Status::InvalidArgument, "unknown control space ", static_cast<int>(s));
}

PhiTheta CurveSegment::at(double t) const {
  if (line) return {t, side * theta0};
  const double e = 0.5 + k * A * std::cos(t);
  return {phi_c - sigma * k * B * std::sin(t), side * (theta0 + w * (e - theta0))};
}

SearchCurve make_search_curve(double phi0, double theta0, const ForbiddenEllipse& above, const ForbiddenEllipse& below) {
  if (!(phi0 >= -1 && phi0 <= 1)) fail(Status::InvalidArgument, "phi0 must be in [-1, 1], got ", phi0);
  if (!(theta0 >= -1 && theta0 <= 1)) fail(Status::InvalidArgument, "theta0 must be in [-1, 1], got ", theta0);
  const ControlSpace space = control_space_of(theta0);
  const double a = std::abs(theta0);
  const double w = blend_weight(space, a);
  if (w == 0) return external_curve(space, phi0, theta0);
  CurveSegment seg;
  seg.theta0 = a;
  seg.w = w;
  // Apex views from above search around the ceiling ellipse, from below around the floor's.
  const bool from_above = phi0 >= 0;
  const ForbiddenEllipse shape = shape_or_default(from_above ? above : below);
  seg.A = shape.a_theta;
  seg.B = shape.a_phi;
  seg.phi_c = from_above ? 1.0 : -1.0;
  seg.sigma = from_above ? 1.0 : -1.0;
  const double u = (a - 0.5) / seg.A, v = seg.sigma * (seg.phi_c - phi0) / seg.B;
  seg.k = std::hypot(u, v);
  if (seg.k < kMinEllipseScale) return external_curve(space, phi0, theta0);
  SearchCurve c;
  c.space = space;
  c.t0 = std::atan2(v, u);
  const geometry::Vec2 range = valid_range(seg, c.t0, control_interval(space));
  seg.lo = range.x();
  seg.hi = range.y();
  seg.side = theta0 < 0 ? -1.0 : 1.0;
  c.segments.push_back(seg);
  seg.side = -seg.side;  // the mirror image about the 180-degree line
  c.segments.push_back(seg);
  return c;
}

double golden_section(const std::function<double(double)>& f, double lo, double hi, double tol) {
  const double g = (std::sqrt(5.0) - 1) / 2;
  double a = lo, b = hi;
  double c = b - g * (b - a), d = a + g * (b - a);
  double fc = f(c), fd = f(d);
  while (b - a > tol) {
    if (fc <= fd) {
      b = d, d = c, fd = fc;
      c = b - g * (b - a), fc = f(c);
    } else {
      a = c, c = d, fc = fd;
      d = a + g * (b - a), fd = f(d);
    }
  }
  return fc <= fd ? c : d;
}

CurveMinimum minimise_on_curve(const SearchCurve& curve, const std::function<double(const PhiTheta&)>& cost,
                               int samples, double tol) {
  if (curve.segments.empty()) fail(Status::InvalidArgument, "search curve has no segment");
  if (samples < 2) fail(Status::InvalidArgument, "samples must be >= 2, got ", samples);
  const PhiTheta start = curve.segments[0].at(curve.t0);
  auto dist = [&](const PhiTheta& p) { return std::hypot(p.phi - start.phi, p.theta - start.theta); };
  CurveMinimum best;
  best.cost = std::numeric_limits<double>::infinity();
  auto consider = [&](int seg, double t, double f) {
    const PhiTheta p = curve.segments[seg].at(t);
    if (f < best.cost - kTieCost || (f <= best.cost + kTieCost && dist(p) < dist(best.point))) {
      best = {seg, t, f, p};
    }
  };
  for (int s = 0; s < static_cast<int>(curve.segments.size()); ++s) {
    const CurveSegment& seg = curve.segments[s];
    auto f = [&](double t) { return cost(seg.at(t)); };
    std::vector<double> ts;
    for (int i = 0; i <= samples; ++i) ts.push_back(seg.lo + (seg.hi - seg.lo) * i / samples);
    if (s == 0) ts.push_back(std::clamp(curve.t0, seg.lo, seg.hi));
    std::sort(ts.begin(), ts.end());
    std::vector<double> fs(ts.size());
    size_t arg = 0;
    for (size_t i = 0; i < ts.size(); ++i) {
      fs[i] = f(ts[i]);
      if (fs[i] < fs[arg]) arg = i;
    }
    for (size_t i = 0; i < ts.size(); ++i) consider(s, ts[i], fs[i]);
    const double lo = ts[arg == 0 ? 0 : arg - 1], hi = ts[std::min(arg + 1, ts.size() - 1)];
    if (hi > lo) {
      const double t = golden_section(f, lo, hi, tol);
      consider(s, t, f(t));
    }
  }
  return best;
}

}  // namespace dronecine::manipulate
