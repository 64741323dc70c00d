#pragma once
// Search curves of the position manipulator (paper section 5, figure "search curves"): the
// curve in (phi, theta) that the new viewpoint is searched on, chosen by the control space the
// viewpoint started in. docs/manipulators.md draws them.
#include <functional>
#include <vector>

#include "toric/drone_toric_space.hpp"

namespace dronecine::manipulate {

enum class ControlSpace : int { ExternalA = 0, ExternalApexA = 1, Apex = 2, ExternalApexB = 3, ExternalB = 4 };

// The control space of a start theta (same boundaries as toric::region_of).
ControlSpace control_space_of(double theta);
// The |theta| interval a control space's curve may cover; the apex one overlaps both
// external-apex regions.
geometry::Vec2 control_interval(ControlSpace s);

struct PhiTheta {
  double phi = 0, theta = 0;
};

// The floor/ceiling ellipse of one half of the parameter space: centred at
// (|theta| = 0.5, phi = +-1) with semi-axes (a_theta, a_phi). Zero axes: no forbidden area.
struct ForbiddenEllipse {
  double a_theta = 0, a_phi = 0;
};

// One smooth piece. Ellipse pieces: |theta|(t) = theta0 + w (0.5 + k A cos t - theta0),
// phi(t) = phi_c - sigma k B sin t, t in [lo, hi] within [0, pi], on the side `side` (+1 / -1)
// of the line of interest. Line pieces (external views): theta = side * |theta0|, phi = t.
struct CurveSegment {
  bool line = false;
  double side = 1;
  double theta0 = 0;          // |theta| of the start
  double w = 1;               // 0: external behaviour (vertical), 1: apex ellipse
  double k = 0, A = 0.5, B = 1;
  double phi_c = 1, sigma = 1;
  double lo = 0, hi = 0;
  PhiTheta at(double t) const;
};

struct SearchCurve {
  ControlSpace space = ControlSpace::Apex;
  std::vector<CurveSegment> segments;  // the start's segment first, then its mirror image
  double t0 = 0;                       // parameter of the start on segments[0]
};

// The search curve through (phi0, theta0); `above`/`below` are the ceiling and floor ellipses
// of the surface searched (the apex curves are concentric to the one on their side).
SearchCurve make_search_curve(double phi0, double theta0, const ForbiddenEllipse& above, const ForbiddenEllipse& below);

// Golden-section search of a unimodal f on [lo, hi] to a bracket of tol; returns the argmin.
double golden_section(const std::function<double(double)>& f, double lo, double hi, double tol);

struct CurveMinimum {
  int segment = 0;
  double t = 0;
  double cost = 0;
  PhiTheta point;
};

// Minimum of cost over the curve: `samples` evenly spaced samples per segment (plus the start)
// pick the bracket, golden-section search refines it. Ties go to the point nearest the start
// (in (phi, theta)), so an unchanged manipulation stays where it started.
CurveMinimum minimise_on_curve(const SearchCurve& curve, const std::function<double(const PhiTheta&)>& cost,
                               int samples = 24, double tol = 1e-7);

}  // namespace dronecine::manipulate
