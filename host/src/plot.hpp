#pragma once
// Line charts as SVG (cairo): axes with round tick values, a title, axis labels and a legend.
#include <limits>
#include <string>
#include <vector>

#include "draw.hpp"

namespace host {

struct Series {
  std::string name;
  Rgb colour{0, 0, 0};
  std::vector<double> x, y;
  std::vector<double> dash = {};  // pixels; empty: solid
};

struct PlotAxes {
  std::string title, x_label, y_label;
  // The y range drawn; NaN: from the data (0 to the largest value, rounded up to a tick).
  double y_min = std::numeric_limits<double>::quiet_NaN(), y_max = std::numeric_limits<double>::quiet_NaN();
};

// Throws HostError if the file cannot be written.
void write_line_plot(const std::string& path, const PlotAxes& axes, const std::vector<Series>& series);

}  // namespace host
