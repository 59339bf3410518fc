// Shell mesh primitives (cylinder, box_section) and the Gmsh 4.1 reader: node and element counts, geometry
// against closed forms, connectivity of a hand-written file, error messages naming the .msh file, and a
// cantilever strip meshed from a .msh file against the plate primitive and Euler-Bernoulli.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

#include "case_error.hpp"
#include "wavestrike/common/case_file.hpp"
#include "wavestrike/fe/case_spec.hpp"
#include "wavestrike/fe/io/gmsh.hpp"
#include "wavestrike/fe/model.hpp"
#include "wavestrike/fe/solver.hpp"

using wavestrike::common::CaseError;
using namespace wavestrike::fe;

namespace {

const std::string kData = std::string(WAVESTRIKE_SOURCE_DIR) + "/tests/unit/fe/data";

std::string shell_case(const std::string& geometry) {
  return "case: t\ndimension: 3\ntime: {end: 1.0, output_interval: 0.1}\nmaterials:\n"
         "  steel: {type: elastic, density: 7850, youngs_modulus: 2.1e11, poisson_ratio: 0.3}\n"
         "parts:\n  - {name: s, type: shell, material: steel, thickness: 0.002,\n     " +
         geometry + "}\n";
}

using wavestrike::fe::test::error_of;

double quad_area(const Model<3>& m, std::size_t e) {
  const auto& q = m.shells.nodes[e];
  return 0.5 * (m.x0[q[2]] - m.x0[q[0]]).cross(m.x0[q[3]] - m.x0[q[1]]).norm();
}

/// A scratch folder per test (removed first).
std::filesystem::path scratch(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / ("wavestrike_fe_" + name);
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_text(const std::filesystem::path& path, const std::string& text) { std::ofstream(path) << text; }

std::string gmsh_error(const std::string& path, const std::string& physical) {
  try {
    read_gmsh(path, physical, GmshElements::quads, "case.yaml:3");
  } catch (const CaseError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

// ---- primitives -------------------------------------------------------------------------------------------

TEST(ShellPrimitive, CylinderNodesOnRadiusAndFacetedArea) {
  const double r = 0.3, len = 1.2;
  const int na = 12, nl = 5;
  const auto spec = load_case_string(
      shell_case("cylinder: {centre: [1, 2, 3], axis: y, radius: 0.3, length: 1.2, elements: [12, 5]}"), "c.yaml");
  const auto m = build_model<3>(spec);
  ASSERT_EQ(m.nodes(), static_cast<std::size_t>(na * (nl + 1)));  // the seam is shared, not duplicated
  ASSERT_EQ(m.shells.size(), static_cast<std::size_t>(na * nl));
  for (std::size_t i = 0; i < m.nodes(); ++i) {
    const double dx = m.x0[i][0] - 1, dz = m.x0[i][2] - 3;
    EXPECT_NEAR(std::hypot(dx, dz), r, 1e-12);
    EXPECT_GE(m.x0[i][1], 2 - 1e-12);
    EXPECT_LE(m.x0[i][1], 2 + len + 1e-12);
  }
  double area = 0;
  for (std::size_t e = 0; e < m.shells.size(); ++e) area += quad_area(m, e);
  // the faceted surface: n_around flat strips of width chord = 2 R sin(pi / n)
  const double exact = na * 2 * r * std::sin(std::numbers::pi / na) * len;
  EXPECT_NEAR(area, exact, 1e-12 * exact);
  EXPECT_LT(area, 2 * std::numbers::pi * r * len);
  // normals point outwards (the ring runs counter-clockwise about the axis)
  for (std::size_t e = 0; e < m.shells.size(); ++e) {
    const auto& q = m.shells.nodes[e];
    const Eigen::Vector3d n = (m.x0[q[2]] - m.x0[q[0]]).cross(m.x0[q[3]] - m.x0[q[1]]);
    Eigen::Vector3d c = 0.25 * (m.x0[q[0]] + m.x0[q[1]] + m.x0[q[2]] + m.x0[q[3]]);
    c[1] = 0;
    EXPECT_GT(n.dot(c - Eigen::Vector3d(1, 0, 3)), 0);
  }
}

TEST(ShellPrimitive, BoxSectionAreaAndNodes) {
  // axis z: width along x (0.2), height along y (0.1), length 2
  const auto spec = load_case_string(
      shell_case("box_section: {corner: [0, 0, 0], size: [0.2, 0.1, 2.0], axis: z, elements: [4, 2, 10]}"),
      "b.yaml");
  const auto m = build_model<3>(spec);
  const int ring = 2 * (4 + 2);
  EXPECT_EQ(m.nodes(), static_cast<std::size_t>(ring * 11));  // corner edge nodes shared by two walls
  EXPECT_EQ(m.shells.size(), static_cast<std::size_t>(ring * 10));
  double area = 0;
  for (std::size_t e = 0; e < m.shells.size(); ++e) area += quad_area(m, e);
  EXPECT_NEAR(area, 2 * (0.2 + 0.1) * 2.0, 1e-12);
  for (std::size_t i = 0; i < m.nodes(); ++i) {  // every node on a wall
    const auto& p = m.x0[i];
    const bool on_wall = std::abs(p[0]) < 1e-15 || std::abs(p[0] - 0.2) < 1e-15 || std::abs(p[1]) < 1e-15 ||
                         std::abs(p[1] - 0.1) < 1e-15;
    EXPECT_TRUE(on_wall) << p.transpose();
  }
}

TEST(ShellPrimitive, Validation) {
  auto e = error_of(shell_case("cylinder: {centre: [0, 0, 0], axis: z, radius: 0.3, length: 1, elements: [2, 4]}"));
  EXPECT_NE(e.find("n_around must be >= 3"), std::string::npos) << e;
  EXPECT_NE(e.find("bad.yaml:"), std::string::npos) << e;
  e = error_of(shell_case("cylinder: {centre: [0, 0, 0], axis: z, radius: -1, length: 1, elements: [8, 4]}"));
  EXPECT_NE(e.find("radius"), std::string::npos) << e;
  e = error_of(shell_case("cylinder: {centre: [0, 0, 0], axis: w, radius: 1, length: 1, elements: [8, 4]}"));
  EXPECT_NE(e.find("axis"), std::string::npos) << e;
  e = error_of(shell_case("box_section: {corner: [0, 0, 0], size: [0.2, 0, 2], axis: z, elements: [1, 1, 1]}"));
  EXPECT_NE(e.find("size"), std::string::npos) << e;
  e = error_of(shell_case("box_section: {corner: [0, 0, 0], size: [1, 1, 2], axis: z, elements: [1, 0, 1]}"));
  EXPECT_NE(e.find("elements"), std::string::npos) << e;
  e = error_of(shell_case("box_section: {corner: [0, 0, 0], size: [1, 1, 2], axis: z, elements: [1, 1.5, 1]}"));
  EXPECT_NE(e.find("integers"), std::string::npos) << e;
  e = error_of(shell_case("cylinder: {centre: [0, 0, 0], axis: z, radius: 1, length: 1, elements: [8, 4], n: 3}"));
  EXPECT_NE(e.find("allowed"), std::string::npos) << e;
  e = error_of(shell_case(
      "plate: {corner: [0, 0, 0], edge1: [1, 0, 0], edge2: [0, 1, 0], elements: [1, 1]},\n     "
      "cylinder: {centre: [0, 0, 0], axis: z, radius: 1, length: 1, elements: [8, 4]}"));
  EXPECT_NE(e.find("give one of"), std::string::npos) << e;
  // shells, and so their primitives, are 3D only
  std::string two_d = shell_case("cylinder: {centre: [0, 0, 0], axis: z, radius: 1, length: 1, elements: [8, 4]}");
  two_d.replace(two_d.find("dimension: 3"), 12, "dimension: 2");
  e = error_of(two_d);
  EXPECT_NE(e.find("shells are 3D"), std::string::npos) << e;
}

// ---- Gmsh reader ------------------------------------------------------------------------------------------

TEST(GmshReader, PlateQuadsAndEdgeLines) {
  const auto plate = read_gmsh(kData + "/plate_2x2.msh", "plate", GmshElements::quads, "");
  ASSERT_EQ(plate.nodes.size(), 9u);
  ASSERT_EQ(plate.quads.size(), 4u);
  EXPECT_TRUE(plate.lines.empty());
  // nodes sorted by tag: tag t at (0.5 ((t-1) % 3), 0.5 ((t-1) / 3), 0)
  for (std::size_t i = 0; i < 9; ++i) {
    EXPECT_EQ(plate.tags[i], static_cast<long long>(i + 1));
    EXPECT_DOUBLE_EQ(plate.nodes[i][0], 0.5 * (i % 3));
    EXPECT_DOUBLE_EQ(plate.nodes[i][1], 0.5 * static_cast<double>(i / 3));
  }
  const std::array<int, 4> q0{0, 1, 4, 3}, q3{4, 5, 8, 7};  // tags 1 2 5 4 and 5 6 9 8
  EXPECT_EQ(plate.quads[0], q0);
  EXPECT_EQ(plate.quads[3], q3);
  const auto edge = read_gmsh(kData + "/plate_2x2.msh", "edge", GmshElements::lines, "");
  ASSERT_EQ(edge.nodes.size(), 3u);
  ASSERT_EQ(edge.lines.size(), 2u);
  EXPECT_EQ(edge.tags[0], 3);
  EXPECT_EQ(edge.tags[2], 9);
  const std::array<int, 2> l1{1, 2};  // tags 6 9
  EXPECT_EQ(edge.lines[1], l1);
}

TEST(GmshReader, PartsOfOneFileShareNodes) {
  const auto dir = scratch("gmsh_share");
  std::filesystem::copy_file(kData + "/plate_2x2.msh", dir / "plate.msh");
  write_text(dir / "case.yaml",
             "case: t\ndimension: 3\ntime: {end: 1.0, output_interval: 0.1}\nmaterials:\n"
             "  steel: {type: elastic, density: 7850, youngs_modulus: 2.1e11, poisson_ratio: 0.3}\n"
             "parts:\n"
             "  - {name: p, type: shell, material: steel, thickness: 0.002, mesh: {file: plate.msh, physical: plate}}\n"
             "  - {name: c, type: cable, material: steel, area: 1.0e-4, mesh: {file: plate.msh, physical: edge}}\n");
  const auto spec = load_case((dir / "case.yaml").string());
  const auto m = build_model<3>(spec);
  EXPECT_EQ(m.nodes(), 9u);  // the edge's 3 nodes are the plate's
  EXPECT_EQ(m.shells.size(), 4u);
  EXPECT_EQ(m.trusses.size(), 2u);
  for (std::size_t e = 0; e < m.trusses.size(); ++e)
    for (int k = 0; k < 2; ++k) EXPECT_NEAR(m.x0[m.trusses.nodes[e][k]][0], 1.0, 1e-15);
  double area = 0;
  for (std::size_t e = 0; e < m.shells.size(); ++e) area += quad_area(m, e);
  EXPECT_NEAR(area, 1.0, 1e-15);
}

// A 2D beam from the physical curve: per-element rest length and angle from the nodes; the contact
// interface gets the tributary length of each node.
TEST(GmshReader, BeamIn2D) {
  const auto dir = scratch("gmsh_beam");
  std::filesystem::copy_file(kData + "/plate_2x2.msh", dir / "plate.msh");
  write_text(dir / "case.yaml",
             "case: t\ndimension: 2\ntime: {end: 1.0, output_interval: 0.1}\nmaterials:\n"
             "  steel: {type: elastic, density: 7850, youngs_modulus: 2.1e11, poisson_ratio: 0.3}\n"
             "parts:\n  - {name: b, type: beam, material: steel, thickness: 0.01, contact: true,\n"
             "     mesh: {file: plate.msh, physical: edge}}\n");
  const auto m = build_model<2>(load_case((dir / "case.yaml").string()));
  ASSERT_EQ(m.nodes(), 3u);
  ASSERT_EQ(m.beams.size(), 2u);
  for (std::size_t e = 0; e < 2; ++e) {
    EXPECT_NEAR(m.beams.rest_length[e], 0.5, 1e-15);
    EXPECT_NEAR(m.beams.rest_angle[e], std::numbers::pi / 2, 1e-15);
  }
  ASSERT_EQ(m.interface_area.size(), 3u);
  EXPECT_NEAR(m.interface_area[0] + m.interface_area[1] + m.interface_area[2], 1.0, 1e-15);
  EXPECT_NEAR(m.interface_area[1], 0.5, 1e-15);
  // a surface group is not a curve
  write_text(dir / "bad.yaml",
             "case: t\ndimension: 2\ntime: {end: 1.0, output_interval: 0.1}\nmaterials:\n"
             "  steel: {type: elastic, density: 7850, youngs_modulus: 2.1e11, poisson_ratio: 0.3}\n"
             "parts:\n  - {name: b, type: beam, material: steel, thickness: 0.01,\n"
             "     mesh: {file: plate.msh, physical: plate}}\n");
  try {
    load_case((dir / "bad.yaml").string());
    ADD_FAILURE() << "no error";
  } catch (const CaseError& err) {
    const std::string w = err.what();
    EXPECT_NE(w.find("plate.msh"), std::string::npos) << w;
    EXPECT_NE(w.find("a curve of lines"), std::string::npos) << w;
    EXPECT_NE(w.find("bad.yaml:8"), std::string::npos) << w;  // who asked: the mesh: line
  }
}

TEST(GmshReader, Errors) {
  const auto dir = scratch("gmsh_errors");
  const std::string good = read_text(kData + "/plate_2x2.msh");
  // wrong version
  std::string t = good;
  t.replace(t.find("4.1 0 8"), 7, "2.2 0 8");
  write_text(dir / "v22.msh", t);
  auto e = gmsh_error((dir / "v22.msh").string(), "plate");
  EXPECT_NE(e.find("v22.msh:2"), std::string::npos) << e;
  EXPECT_NE(e.find("version 2.2"), std::string::npos) << e;
  // binary
  t = good;
  t.replace(t.find("4.1 0 8"), 7, "4.1 1 8");
  write_text(dir / "bin.msh", t);
  e = gmsh_error((dir / "bin.msh").string(), "plate");
  EXPECT_NE(e.find("binary"), std::string::npos) << e;
  // a physical name not in the file: lists the names, says who asked
  e = gmsh_error(kData + "/plate_2x2.msh", "deck");
  EXPECT_NE(e.find("plate_2x2.msh"), std::string::npos) << e;
  EXPECT_NE(e.find("no physical group named 'deck'"), std::string::npos) << e;
  EXPECT_NE(e.find("edge, plate"), std::string::npos) << e;
  EXPECT_NE(e.find("case.yaml:3"), std::string::npos) << e;
  // a curve asked for as a shell surface
  e = gmsh_error(kData + "/plate_2x2.msh", "edge");
  EXPECT_NE(e.find("dimension 1"), std::string::npos) << e;
  // truncated in $Nodes
  t = good.substr(0, good.find("0.5 0.5 0"));
  write_text(dir / "cut.msh", t);
  e = gmsh_error((dir / "cut.msh").string(), "plate");
  EXPECT_NE(e.find("cut.msh:"), std::string::npos) << e;
  EXPECT_NE(e.find("truncated"), std::string::npos) << e;
  // a node tag not defined
  t = good;
  t.replace(t.find("4 5 6 9 8"), 9, "4 5 6 99 8");
  write_text(dir / "tag.msh", t);
  e = gmsh_error((dir / "tag.msh").string(), "plate");
  EXPECT_NE(e.find("tag.msh:49"), std::string::npos) << e;
  EXPECT_NE(e.find("node tag 99"), std::string::npos) << e;
  // a bad count
  t = good;
  t.replace(t.find("2 1 3 4"), 7, "2 1 3 5");
  write_text(dir / "count.msh", t);
  e = gmsh_error((dir / "count.msh").string(), "plate");
  EXPECT_NE(e.find("count.msh:"), std::string::npos) << e;
  // a missing section
  t = good.substr(0, good.find("$Elements"));
  write_text(dir / "noel.msh", t);
  e = gmsh_error((dir / "noel.msh").string(), "plate");
  EXPECT_NE(e.find("no $Elements section"), std::string::npos) << e;
  // a triangle in the requested group
  t = good;
  t.replace(t.find("3 7 1 7"), 7, "4 8 1 8");
  t.replace(t.find("$EndElements"), 12, "2 1 2 1\n8 1 2 5\n$EndElements");
  write_text(dir / "tri.msh", t);
  e = gmsh_error((dir / "tri.msh").string(), "plate");
  EXPECT_NE(e.find("element of type 2"), std::string::npos) << e;
  // from the case loader: a CaseError naming the .msh file
  write_text(dir / "case.yaml", shell_case("mesh: {file: v22.msh, physical: plate}"));
  try {
    load_case((dir / "case.yaml").string());
    ADD_FAILURE() << "no error";
  } catch (const CaseError& err) {
    EXPECT_NE(std::string(err.what()).find("v22.msh:2"), std::string::npos) << err.what();
  }
}

// ---- end to end: the cantilever shell strip of cases/fe_cantilever_shell_3d from a .msh file -------------

namespace {

/// The strip L x b in the x-y plane, nx x 1 quads, as a Gmsh 4.1 file with the physical surface "strip".
std::string strip_msh(double len, double b, int nx) {
  std::ostringstream s;
  s.precision(17);
  const int nn = 2 * (nx + 1);
  s << "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$PhysicalNames\n1\n2 7 \"strip\"\n$EndPhysicalNames\n"
    << "$Entities\n0 0 1 0\n3 0 0 0 " << len << " " << b << " 0 1 7 0\n$EndEntities\n"
    << "$Nodes\n1 " << nn << " 1 " << nn << "\n2 3 0 " << nn << "\n";
  for (int t = 1; t <= nn; ++t) s << t << "\n";
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i <= nx; ++i) s << len * i / nx << " " << b * j << " 0\n";
  s << "$EndNodes\n$Elements\n1 " << nx << " 1 " << nx << "\n2 3 3 " << nx << "\n";
  for (int i = 0; i < nx; ++i)
    s << i + 1 << " " << i + 1 << " " << i + 2 << " " << nx + 1 + i + 2 << " " << nx + 1 + i + 1 << "\n";
  s << "$EndElements\n";
  return s.str();
}

std::string cantilever_case(const std::string& geometry) {
  return "case: strip\ndimension: 3\ntime: {end: 0.0, output_interval: 5.0e-4}\n"
         "relaxation: {damping: 105.0, tolerance: 1.0e-8, hold_steps: 200, max_time: 2.0}\n"
         "materials:\n  steel: {type: elastic, density: 7850.0, youngs_modulus: 2.1e11, poisson_ratio: 0.0}\n"
         "parts:\n  - {name: strip, type: shell, material: steel, thickness: 0.01, " +
         geometry +
         "}\n"
         "boundary:\n  - {box: {min: [0, 0, 0], max: [0, 0.05, 0]}, fix: [x, y, z, rx, ry, rz]}\n"
         "loads:\n  - {box: {min: [1, 0, 0], max: [1, 0.05, 0]}, force: [0, 0, -0.5], phase: relaxation}\n";
}

double relaxed_tip_deflection(const CaseSpec& spec) {
  Solver<3> s(spec);
  s.set_phase(Phase::relaxation, spec.relaxation.damping);
  s.relax(spec.relaxation);
  const auto& m = s.model();
  NodeSelector tip;
  tip.at = {1, 0, 0};
  const int n = select_nodes(m, tip)[0];
  return m.x[n][2] - m.x0[n][2];
}

}  // namespace

// Same case as FeValidation.CantileverShell3D: P = 1 N, EI = E b t^3 / 12 = 875 N m^2, L = 1 m.
TEST(GmshCantilever, StripFromMshMatchesPlateAndEulerBernoulli) {
  const auto dir = scratch("gmsh_cantilever");
  write_text(dir / "strip.msh", strip_msh(1.0, 0.05, 10));
  write_text(dir / "case.yaml", cantilever_case("mesh: {file: strip.msh, physical: strip}"));
  const auto from_msh = load_case((dir / "case.yaml").string());
  const auto plate = load_case_string(
      cantilever_case("plate: {corner: [0, 0, 0], edge1: [1, 0, 0], edge2: [0, 0.05, 0], elements: [10, 1]}"),
      "plate.yaml");
  const auto mm = build_model<3>(from_msh);
  EXPECT_EQ(mm.nodes(), 22u);
  EXPECT_EQ(mm.shells.size(), 10u);
  const double d_msh = relaxed_tip_deflection(from_msh), d_plate = relaxed_tip_deflection(plate);
  const double ei = 2.1e11 * 0.05 * std::pow(0.01, 3) / 12, delta = 1.0 / (3 * ei);
  EXPECT_NEAR(-d_msh, delta, 0.01 * delta);
  EXPECT_NEAR(d_msh, d_plate, 1e-6 * delta);  // same mesh, same node order within each element
}
