#pragma once
// The FE's field frames (common::FieldSeriesWriter, DESIGN.md "Files a run writes"): one per element
// family, each point a model node with its displacement and velocity.
//   line_frame:  trusses and beams as a Polyline; cells axial_force, stress, effective_plastic_strain
//   shell_frame: shells as Quadrilaterals; cells von_mises_stress, effective_plastic_strain
//   rigid_frame: the rigid bodies' nodes as a Polyvertex

#include "wavestrike/common/field_output.hpp"
#include "wavestrike/fe/solver.hpp"

namespace wavestrike::fe {

template <int D>
common::FieldFrame line_frame(const Solver<D>& s);
template <int D>
common::FieldFrame shell_frame(const Solver<D>& s);
template <int D>
common::FieldFrame rigid_frame(const Solver<D>& s);

}  // namespace wavestrike::fe
