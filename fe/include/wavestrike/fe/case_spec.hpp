#pragma once
// The FE case file parsed into typed structs (CONVENTIONS.md: "Case files are parsed once into typed
// structs"). Every number is validated by load_case(); the solver never sees YAML. All values SI, angles
// converted to radians on load. Points are stored with 3 components; 2D cases leave z = 0.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace wavestrike::fe {

using Point3 = std::array<double, 3>;

/// A piecewise-linear time curve f(t), constant beyond its ends.
struct CurveSpec {
  std::string name;
  std::vector<double> t, value;
  double at(double time) const;
};

/// Isotropic hardening: sigma_bar(eps_p) = yield_stress + H eps_p (linear), or a piecewise-linear table
/// of (effective plastic strain, flow stress) continued with its last slope.
struct MaterialSpec {
  std::string name;
  enum class Kind { elastic, j2 } kind = Kind::elastic;
  double density = 0, youngs_modulus = 0, poisson_ratio = 0;
  double yield_stress = 0, hardening_modulus = 0;
  std::vector<double> curve_plastic_strain, curve_stress;  ///< empty: linear hardening
  /// j2 `failure_strain`: effective plastic strain at which a shell erodes (unset: never)
  std::optional<double> failure_strain;
};

/// A reference to nodes: by coordinates (`at`, the node within tolerance), by part, or by a box.
struct NodeSelector {
  enum class Kind { at, part, box } kind = Kind::at;
  Point3 at{}, box_min{}, box_max{};
  std::string part;
  bool nearest = false;  ///< `at`: the nearest node, whatever its distance (probes)
  std::string file;  ///< where it was given, for messages
  int line = 0;
};

struct LineMesh {
  Point3 from{}, to{};
  int elements = 1;
  std::optional<double> length;  ///< unstretched length (cables); default: the distance
};

/// An explicit mesh of a part: from a shell primitive (cylinder, box_section) or read from a Gmsh file.
/// Element entries index `nodes`.
struct ElementMesh {
  std::vector<Point3> nodes;
  std::vector<std::array<int, 4>> quads;  ///< shells, counter-clockwise seen from the normal side
  std::vector<std::array<int, 2>> lines;  ///< cables, beams
  /// Gmsh: the file (absolute path) and the node tags, so that parts of one file share their nodes by tag
  /// rather than by coordinates. Empty for the primitives.
  std::string source;
  std::vector<long long> tags;
};

struct ConstraintSpec {
  std::vector<std::string> dofs;  ///< "x","y","z","rx","ry","rz"
  bool relaxation_only = false;
};

struct RigidShapeSpec {
  enum class Kind { polygon, circle, box, cylinder } kind = Kind::polygon;
  std::vector<Point3> points;  ///< polygon vertices (2D), counter-clockwise
  Point3 centre{};
  double radius = 0, node_spacing = 0;
  Point3 size{};  ///< box edge lengths
  double length = 0;  ///< cylinder length along its axis (z)
};

struct PartSpec {
  std::string name;
  enum class Kind { rigid, cable, beam, shell } kind = Kind::rigid;
  bool contact = false;
  std::string material;
  // cable / beam
  LineMesh line;
  double area = 0;  ///< cable cross-section area
  bool tension_only = true;
  double axial_damping = 0.05;  ///< cable dashpot, fraction of the element's critical damping
  double thickness = 0, width = 1.0;  ///< beam section (2D: width = out-of-plane depth)
  int integration_points = 5;          ///< through the thickness
  bool plane_strain = false;           ///< beam: E/(1 - nu^2) (elastic only)
  // shell: a rectangular (parallelogram) plate corner + i edge1/n1 + j edge2/n2
  Point3 plate_corner{}, plate_edge1{}, plate_edge2{};
  int plate_n1 = 1, plate_n2 = 1;
  /// shell `cylinder` / `box_section` / `mesh`, cable or beam `mesh`: set instead of the plate or the line
  std::optional<ElementMesh> mesh;
  double hourglass = 0.1;  ///< Belytschko-Tsay hourglass coefficient r
  // rigid
  RigidShapeSpec shape;
  double mass = 0;
  std::optional<std::vector<double>> inertia;  ///< 2D: [Izz]; 3D: [Ixx, Iyy, Izz] or 6 (xx yy zz xy yz zx)
  std::optional<Point3> centre_of_gravity;
  Point3 velocity{}, angular_velocity{};  ///< initial; angular in rad/s (case: deg/s)
  std::vector<ConstraintSpec> constraints;
  std::optional<Point3> prescribed_velocity;
  std::string prescribed_curve;
  /// rigid `tie`: existing (deformable) nodes slaved to the body, e.g. a trolley carrying a structure; their
  /// mass joins the body's. Without `shape` the body has no surface nodes of its own.
  std::optional<NodeSelector> tie;
  bool has_shape = true;
  std::string where;
};

struct BoundarySpec {
  NodeSelector nodes;
  std::vector<std::string> fix;
  std::optional<Point3> velocity;  ///< prescribed velocity of those dofs
  std::string curve;
};

struct LoadSpec {
  NodeSelector nodes;
  Point3 force{};
  Point3 moment{};
  std::string curve;  ///< empty: constant
  enum class Phase { always, relaxation, transient } phase = Phase::always;  ///< when the load acts
};

/// Initial velocity of the deformable nodes a selector picks (rigid bodies have their own `velocity`).
struct InitialVelocitySpec {
  NodeSelector nodes;
  Point3 velocity{};
};

/// A symmetry plane x_axis = at: its nodes keep the normal translation and the two in-plane rotations fixed
/// (the mirror image's conditions; a node slaved to a rigid body is left to the body's constraints).
struct SymmetrySpec {
  int axis = 0;
  double at = 0;
};

struct LumpedMassSpec {
  NodeSelector nodes;
  double mass = 0;
};

struct SpringSpec {
  NodeSelector a;
  std::optional<NodeSelector> b;  ///< absent: to the ground at a's initial position
  double stiffness = 0, damping = 0;
};

/// `seabed:` a flat seabed under the cable parts (mooring lines): penalty contact with optional Coulomb
/// friction (fe/contact/seabed.hpp). `level` is the height along the up axis (y in 2D, z in 3D).
struct SeabedSpec {
  bool enabled = false;
  double level = 0, friction = 0, stiffness_ratio = 0.1, damping_ratio = 0.2;
};

/// A probe sampled at every output into history.csv.
struct ProbeSpec {
  std::string name;
  enum class Kind { node, body, energy, cable } kind = Kind::node;
  NodeSelector node;
  std::string body;
  /// cable probes: the cable part, and which end (`from` or `to`: its first or last node)
  std::string cable, end;
  /// node: displacement|velocity|position|reaction|rotation; body: position|velocity|angle|angular_velocity|
  /// angular_momentum; energy: kinetic|internal|external_work|total; cable: tension (the force the line
  /// exerts on the support at `end`) | touchdown (position of the last node on the seabed counted from the
  /// `from` end: the touchdown point)
  std::string quantity;
  std::string component;  ///< x|y|z|magnitude
};

/// A measured or published time series read from a CSV file (first column t [s], second the value).
struct ReferenceSeries {
  std::string file;  ///< absolute path (the case gives it relative to the case file)
  std::vector<double> t, value;
};

/// A metric written to summary.json, computed from a probe.
struct MetricSpec {
  std::string name, probe;
  /// relaxed (value at the end of relaxation) | final | max | min | mean | amplitude | frequency |
  /// max_relative_drift (max |p(t) - p(0)| / |p(0)|) | final_tilt (see symmetry) |
  /// rms_error (RMS of probe - reference_file at the reference's times in the window; pass: <= tolerance)
  std::string kind;
  std::optional<ReferenceSeries> reference_series;  ///< rms_error: the `reference_file`
  std::optional<double> reference, tolerance, relative_tolerance;
  double window_start = 0;  ///< transient-time window for amplitude/frequency/min/max/mean
  std::optional<double> window_end;
  /// final_tilt: the body's symmetry angle [deg] (90 for a square, 180 for a rectangle) and the tilt
  /// of its reference face at the start [deg], added to the probe's rotation since the start
  double symmetry = 0, offset = 0;
  std::string unit, note;
};

/// A plot of probes against time with reference series (summary.json "plots", rendered to DIR/file).
struct PlotSpec {
  std::string file, title, ylabel;
  std::vector<std::string> probes;
  struct Reference {
    ReferenceSeries series;
    std::string label, style;  ///< style: points | line | dashed
  };
  std::vector<Reference> references;
};

struct RelaxationSpec {
  bool enabled = false;
  double damping = 0;             ///< mass-proportional damping coefficient c [1/s]
  double tolerance = 1e-8;        ///< converged when KE <= tolerance * peak KE ...
  int hold_steps = 20;            ///< ... for this many consecutive steps
  double min_time = 0, max_time = 0;
};

struct CaseSpec {
  std::string file, name, description;
  int dimension = 2;
  double end_time = 0, output_interval = 0, safety_factor = 0.9;
  /// time.restart_interval [s]: the stand-alone run writes restart.h5 at the first output at or after each
  /// multiple of it (unset: end_time / 4). The coupled job's restarts follow coupling.restart_interval.
  std::optional<double> restart_interval;
  std::optional<double> max_step;  ///< upper bound on the step [s]
  double min_step_ratio = 1e-3;    ///< fail when dt < ratio * initial dt
  /// time.shell_strain_geometry: "current" (the shells' step rates in the geometry at x^n, Belytschko-Lin-Tsay)
  /// or "midstep" (at x^{n-1/2}; ShellSet::midstep_strain).
  bool shell_midstep_strain = false;
  bool write_fields = true;
  double field_interval = 0;  ///< field frames every this many seconds (0: every output)
  Point3 gravity{};
  RelaxationSpec relaxation;
  std::vector<CurveSpec> curves;
  std::vector<MaterialSpec> materials;
  std::vector<PartSpec> parts;
  std::vector<BoundarySpec> boundaries;
  std::vector<LoadSpec> loads;
  std::vector<LumpedMassSpec> lumped_masses;
  std::vector<InitialVelocitySpec> initial_velocities;
  std::vector<SymmetrySpec> symmetry;
  std::vector<SpringSpec> springs;
  SeabedSpec seabed;
  std::vector<ProbeSpec> probes;
  std::vector<MetricSpec> metrics;
  std::vector<PlotSpec> plots;

  const CurveSpec* curve(const std::string& n) const;
  const MaterialSpec* material(const std::string& n) const;
};

/// Parses and validates a case file; throws common::CaseError (file, line, key, allowed values).
CaseSpec load_case(const std::string& path);
/// The `structure:` section of a coupled case (the FE model, plus `backend: fe`), same validation.
CaseSpec load_structure_case(const std::string& path);
/// Same, from text (tests).
CaseSpec load_case_string(const std::string& text, const std::string& file);

}  // namespace wavestrike::fe
