#include "plan/path.hpp"

namespace dronecine::plan {

double polyline_length(const std::vector<Vec3>& pts) {
  double len = 0;
  for (size_t i = 1; i < pts.size(); ++i) len += (pts[i] - pts[i - 1]).norm();
  return len;
}

const char* status_name(PlanStatus s) {
  switch (s) {
    case PlanStatus::Exact: return "exact";
    case PlanStatus::Approximate: return "approximate";
    case PlanStatus::NoPath: return "no path";
    case PlanStatus::InvalidStart: return "invalid start";
    case PlanStatus::InvalidGoal: return "invalid goal";
    case PlanStatus::Timeout: return "timeout";
  }
  return "unknown";
}

}  // namespace dronecine::plan
