#pragma once
// Work of the contact forces on the structure over one window. The FE holds the window's forces
// constant over its sub-steps, so the work on the interface nodes is exactly F . (x(t+dt) - x(t)),
// computed by the coupler from the forces it sent and the node positions the FE reports.

#include <span>
#include <stdexcept>

namespace wavestrike::coupler {

inline double interface_work(std::span<const double> forces, std::span<const double> x_start,
                             std::span<const double> x_end) {
  if (forces.size() != x_start.size() || forces.size() != x_end.size())
    throw std::invalid_argument("interface_work: arrays of different sizes");
  double w = 0.0;
  for (std::size_t i = 0; i < forces.size(); ++i) w += forces[i] * (x_end[i] - x_start[i]);
  return w;
}

}  // namespace wavestrike::coupler
