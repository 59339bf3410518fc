// Shapes filled on the particle lattice (sph/geometry.hpp). Reference: the exact inside test of the
// shape in its own frame (a square rotated by theta is inside iff its body-frame coordinates are
// within +-a/2), point by point over the lattice.
#include <gtest/gtest.h>

#include <cmath>

#include "wavestrike/common/case_file.hpp"
#include "wavestrike/sph/case_config.hpp"
#include "wavestrike/sph/geometry.hpp"
#include "wavestrike/sph/solver.hpp"

namespace {

using namespace wavestrike;
using namespace wavestrike::sph;

TEST(Geometry, RotatedSquarePolygonMatchesItsBodyFrameTest) {
  const double a = 0.1, th = 5.0 * M_PI / 180, cx = 0.3, cy = 0.3, dp = 0.005;
  Shape sq;
  sq.kind = Shape::Kind::polygon;
  for (auto [u, v] : {std::pair{-0.5, -0.5}, {0.5, -0.5}, {0.5, 0.5}, {-0.5, 0.5}})
    sq.vertices.push_back({cx + a * (u * std::cos(th) - v * std::sin(th)), cy + a * (u * std::sin(th) + v * std::cos(th))});
  Shape box;
  box.kind = Shape::Kind::box;
  box.min = {0.2, 0.2, 0};
  box.max = {0.4, 0.4, 0};
  Shape diff;
  diff.kind = Shape::Kind::difference;
  diff.parts = {box, sq};
  int inside_exact = 0;
  for (const auto& p : fill_lattice(box, 2, dp)) {
    const double dx = p[0] - cx, dy = p[1] - cy;
    const double u = dx * std::cos(th) + dy * std::sin(th), v = -dx * std::sin(th) + dy * std::cos(th);
    const bool in = std::abs(u) < a / 2 && std::abs(v) < a / 2;
    inside_exact += in;
    EXPECT_EQ(sq.contains(p, 2, dp), in) << p[0] << " " << p[1];
  }
  EXPECT_EQ(static_cast<int>(fill_lattice(sq, 2, dp).size()), inside_exact);
  EXPECT_EQ(fill_lattice(diff, 2, dp).size(), fill_lattice(box, 2, dp).size() - inside_exact);
  EXPECT_NEAR(inside_exact * dp * dp, a * a, 0.05 * a * a);  // 400 lattice cells of the 0.01 m^2
}

// A fluid-only 2D case whose fluid is one polygon of the given points (YAML), starting on line 2.
std::string polygon_case(const std::string& points) {
  return "\nname: poly\ndimension: 2\ntime: {end: 1.0, output_interval: 0.1}\n"
         "fluid: {density: 1000, sound_speed: 20, gravity: [0, -9.81]}\nnumerics: {particle_spacing: 0.01}\n"
         "geometry:\n  domain: {min: [-0.1, -0.1], max: [0.3, 0.3]}\n  fluid:\n    - polygon: {points: " +
         points + "}\n";
}

TEST(Geometry, PolygonInTheCaseFile) {
  const SphCase c = parse_sph_case(common::CaseNode::load_string(polygon_case("[[0, 0], [0.2, 0], [0, 0.2]]"), "poly.yaml"));
  // A right triangle of legs 0.2: 20 x 20 lattice cells, those with centres below the hypotenuse.
  EXPECT_EQ(build_particles<2>(c).size(), 190u);  // sum_{k=0}^{19} (19 - k) = 190 strictly inside
  const std::string bad = polygon_case("[[0, 0], [0.2, 0]]");
  try {
    parse_sph_case(common::CaseNode::load_string(bad, "bad.yaml"));
    FAIL();
  } catch (const common::CaseError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.yaml:10"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("at least 3 points"), std::string::npos) << e.what();
  }
}

// A tank wall is as deep as the kernel's support 2h unless the case says otherwise: at h = 2 dp the default
// is 4 layers (a particle at the wall then sums a whole kernel), at h = 1.3 dp it stays 3; a thinner wall that
// the case asks for is kept, with a warning that names the file and line.
TEST(Geometry, TankLayersReachTheKernelSupport) {
  const auto tank_case = [](const std::string& h_over_dp, const std::string& layers) {
    return "name: t\ndimension: 2\ntime: {end: 0.1, output_interval: 0.05}\n"
           "fluid: {density: 1000, sound_speed: 20, gravity: [0, -9.81]}\n"
           "numerics: {particle_spacing: 0.01, h_over_dp: " + h_over_dp + "}\n"
           "geometry:\n  domain: {min: [-0.1, -0.1], max: [0.3, 0.3]}\n"
           "  fluid:\n    - box: {min: [0, 0], max: [0.1, 0.1]}\n"
           "  walls:\n    - tank: {min: [0, 0], max: [0.2, 0.2]" + layers + "}\n";
  };
  const auto load = [](const std::string& text) {
    return parse_sph_case(common::CaseNode::load_string(text, "tank.yaml"));
  };
  EXPECT_EQ(load(tank_case("2.0", "")).walls.at(0).shape.layers, 4);
  EXPECT_EQ(load(tank_case("1.3", "")).walls.at(0).shape.layers, 3);
  EXPECT_EQ(load(tank_case("2.0", "")).default_wall_layers(), 4);
  EXPECT_EQ(load(tank_case("1.3", "")).default_wall_layers(), 3);
  EXPECT_TRUE(load(tank_case("1.3", ", layers: 3")).warnings.empty());
  const SphCase thin = load(tank_case("2.0", ", layers: 3"));
  EXPECT_EQ(thin.walls.at(0).shape.layers, 3);
  ASSERT_EQ(thin.warnings.size(), 1u);
  EXPECT_NE(thin.warnings[0].find("tank.yaml:11"), std::string::npos) << thin.warnings[0];
  EXPECT_NE(thin.warnings[0].find("kernel support"), std::string::npos) << thin.warnings[0];
}

}  // namespace
