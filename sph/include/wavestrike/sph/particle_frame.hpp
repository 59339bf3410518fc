#pragma once
// The particle fields of one output frame (ParaView): velocity, pressure, density, kind, id.
#include "wavestrike/common/field_output.hpp"
#include "wavestrike/sph/solver.hpp"

namespace wavestrike::sph {

template <int D>
common::FieldFrame particle_frame(const Solver<D>& s);

}  // namespace wavestrike::sph
