#pragma once
// The discretised structure: nodes (structure of arrays), element sets, rigid bodies, discrete springs,
// boundary conditions and loads, built once from a CaseSpec (build_model). Solver<D> owns one and steps it.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

#include "wavestrike/common/real.hpp"
#include "wavestrike/fe/case_spec.hpp"
#include "wavestrike/fe/contact/seabed.hpp"
#include "wavestrike/fe/elements/beam2d.hpp"
#include "wavestrike/fe/elements/shell_bt.hpp"
#include "wavestrike/fe/elements/truss.hpp"
#include "wavestrike/fe/rigid/rigid_body.hpp"

namespace wavestrike::fe {

template <int D>
struct Model {
  static constexpr int R = D == 2 ? 1 : 3;  ///< rotational dofs per node
  using V = Vec<D>;
  using W = Eigen::Matrix<Real, R, 1>;

  // ---- nodes (x, v: central difference; v is at the half step t - dt/2) ----
  std::vector<V> v_initial;  ///< the case's initial velocity of each deformable node (initial_velocities)
  std::vector<V> x0, x, v, f_int, f_ext, f_interface, f_work_prev, reaction;
  std::vector<W> rot, omega, m_int, m_ext, m_work_prev;
  std::vector<Real> mass, rot_inertia;
  std::vector<unsigned> fixed;              ///< bits 0..D-1 translations, D..D+R-1 rotations
  std::vector<std::uint8_t> has_rotation;   ///< beams give their nodes a rotational dof
  std::vector<int> body;                    ///< rigid body a node is slaved to, or -1
  std::vector<int> node_part;               ///< part of the node (first part that made it)

  struct Prescribed {
    int node;
    unsigned dofs;  ///< bits as in `fixed`
    V velocity;
    int curve;  ///< -1: constant
  };
  struct Load {
    int node;
    V force;
    W moment;
    int curve;
    int phase;  ///< 0 always, 1 relaxation only, 2 transient only
  };
  struct Spring {
    int a, b;  ///< b = -1: to the ground at `anchor`
    Real stiffness, damping, rest;
    bool axial;  ///< false for a zero-length spring (vector law)
    V anchor, offset0;
    // state
    Real length = 0, elastic_force = 0, damper_force = 0, energy = 0, damper_work = 0;
    V elastic_vec = V::Zero(), damper_vec = V::Zero(), delta = V::Zero();
    bool started = false;
  };
  std::vector<Prescribed> prescribed;
  std::vector<Load> loads;
  std::vector<Spring> springs;
  std::vector<CurveSpec> curves;

  TrussSet<D> trusses;
  BeamSet beams;    ///< used only in 2D
  ShellSet shells;  ///< used only in 3D
  std::vector<RigidBody<D>> bodies;
  V gravity = V::Zero();
  Seabed<D> seabed;

  /// Cable parts as lines: nodes in order from the `from` end (line) or the mesh's order, and the truss
  /// element between nodes[k] and nodes[k + 1] (elements[k]): for the line tensions and the touchdown.
  struct CableLine {
    int part = -1;
    std::vector<int> nodes, elements;
  };
  std::vector<CableLine> cables;

  // the contact interface: rigid-body surface nodes and nodes of contact: true parts (never cable nodes)
  std::vector<int> interface_nodes;
  std::vector<Real> interface_area;
  /// The interface's surface as facets of model node ids: segments (2 per facet) in 2D -- beam elements of
  /// contact parts and the closed outline of a rigid polygon or circle --, quads (4) in 3D -- the shell
  /// elements of contact parts. 3D rigid bodies give none yet (their nodes only).
  std::vector<int> interface_facets;
  /// Per facet: the shell element under it (its erosion takes the facet out of the interface), or -1.
  std::vector<int> interface_facet_shell;

  // node -> element adjacency in fixed order, for the deterministic gather: entry = e * 16 + end * 4 + kind
  // (kind 0 truss, 1 beam, 2 shell)
  std::vector<int> adjacency_start, adjacency;

  std::vector<std::string> part_names;
  std::vector<int> part_kind;  ///< PartSpec::Kind as int

  std::size_t nodes() const { return x.size(); }
  std::size_t elements() const { return trusses.size() + beams.size() + shells.size(); }
  int add_node(const V& p, int part, bool rotation);
};

/// Builds the model of a case (dimension D must equal spec.dimension). Throws common::CaseError for
/// references that only the mesh can check (a point with no node, a load on a rigid node, ...).
template <int D>
Model<D> build_model(const CaseSpec& spec);

/// The nodes a selector picks (at least one; else CaseError naming where the selector was given).
template <int D>
std::vector<int> select_nodes(const Model<D>& m, const NodeSelector& s);

}  // namespace wavestrike::fe
