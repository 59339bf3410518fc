#pragma once
// The columns of the FE's history.csv, one layout for the stand-alone and the coupled run of a case
// (the coupled one adds its coupling columns): time, step, the energies and their balance, every rigid
// body by name, then the case's probes. Generic in 2D and 3D:
//   <body>.x, .y[, .z] [m]           centre of mass
//   <body>.vx, .vy[, .vz] [m/s]      its velocity (at the half step, as the central difference holds it)
//   2D: <body>.angle [deg]           rotation since the start (counter-clockwise)
//       <body>.omega [deg/s]
//   3D: <body>.rx, .ry, .rz [deg]    rotation vector of the rotation since the start (axis x angle,
//                                    spatial frame; |r| is the angle turned, r / |r| the axis)
//       <body>.wx, .wy, .wz [deg/s]  spatial angular velocity

#include <vector>

#include "wavestrike/common/run_output.hpp"
#include "wavestrike/fe/io/probes.hpp"
#include "wavestrike/fe/solver.hpp"

namespace wavestrike::fe {

template <int D>
class HistoryLayout {
 public:
  /// `coupled`: with the coupling columns `phase` (after t) and `n_sub` (before the probes). The
  /// bodies' orientations at construction are the zero of their rotation columns.
  HistoryLayout(const Solver<D>& solver, const std::vector<Probe<D>>& probes, bool coupled);

  const std::vector<common::HistoryWriter::Column>& columns() const { return columns_; }

  /// One row at the solver's current state; `probe_values` in the order of the probes. `phase` and
  /// `n_sub` are used by a coupled layout only.
  std::vector<double> row(const Solver<D>& solver, double dt, const std::vector<double>& probe_values,
                          double phase = 0, double n_sub = 0) const;

 private:
  bool coupled_;
  std::vector<common::HistoryWriter::Column> columns_;
  std::vector<double> angle0_;                     // 2D
  std::vector<Eigen::Quaterniond> orientation0_;   // 3D
};

}  // namespace wavestrike::fe
