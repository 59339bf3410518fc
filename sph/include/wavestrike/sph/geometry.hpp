#pragma once
// Geometry from simple shapes (boxes, circles/spheres, cylinders, tanks, 2D polygons, their union and difference),
// filled on one lattice of spacing dp whose points sit at (k + 1/2) dp from the origin. Fluid and
// walls use the same lattice, so a wall face at x = 0 has its first fluid layer at dp/2 and its first
// wall layer at -dp/2.

#include <array>
#include <string>
#include <vector>

#include "wavestrike/common/real.hpp"

namespace wavestrike::sph {

struct Shape {
  enum class Kind { box, sphere, cylinder, tank, polygon, union_of, difference };
  Kind kind = Kind::box;
  std::array<Real, 3> min{}, max{};  ///< box, tank (inner extent)
  std::array<Real, 3> center{};      ///< sphere (circle in 2D); cylinder base centre
  Real radius = 0, length = 0;       ///< sphere, cylinder
  int axis = 2;                      ///< cylinder axis (0 x, 1 y, 2 z)
  int layers = 3;                    ///< tank wall thickness in particle layers
  bool open_top = true;              ///< tank
  std::vector<std::array<Real, 2>> vertices;  ///< polygon (2D), in order around it
  std::vector<Shape> parts;          ///< union_of, difference (parts[0] minus the rest)

  /// Inside test for a point (first `dim` coordinates used). Tanks contain their wall layers.
  bool contains(const std::array<Real, 3>& x, int dim, Real dp) const;
  /// Axis-aligned bounds enclosing the shape.
  void bounds(std::array<Real, 3>& lo, std::array<Real, 3>& hi, int dim, Real dp) const;
};

/// Lattice points inside `shape`, in lattice order (deterministic).
std::vector<std::array<Real, 3>> fill_lattice(const Shape& shape, int dim, Real dp);

}  // namespace wavestrike::sph
