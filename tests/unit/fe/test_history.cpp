// HistoryLayout: the FE history's columns, generic in 2D and 3D, checked against closed forms: a
// torque-free body spinning about a principal axis turns by omega t about that axis, and a body in free
// fall with no rotation moves by g t^2 / 2.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "wavestrike/common/sim_clock.hpp"
#include "wavestrike/fe/case_spec.hpp"
#include "wavestrike/fe/io/history.hpp"

using namespace wavestrike::fe;

namespace {
template <int D>
double column(const HistoryLayout<D>& layout, const std::vector<double>& row, const std::string& name) {
  for (std::size_t k = 0; k < layout.columns().size(); ++k)
    if (layout.columns()[k].name == name) return row.at(k);
  ADD_FAILURE() << "no column " << name;
  return NAN;
}

template <int D>
void advance(Solver<D>& s, double t_end) {
  const std::int64_t end = wavestrike::common::SimClock::to_ticks_nearest(t_end);
  while (s.time_ticks() < end) s.step_ticks(std::min(s.stable_step_ticks(), end - s.time_ticks()));
}
}  // namespace

TEST(HistoryLayout, ThreeDimensionalBodyByNameWithItsRotationVector) {
  const CaseSpec spec = load_case_string(R"(case: spin
dimension: 3
time: {end: 1.0, output_interval: 0.1, max_step: 1.0e-3}
parts:
  - name: box
    type: rigid
    shape: {box: {centre: [1, 2, 3], size: [1.0, 0.6, 0.3], node_spacing: 0.15}}
    mass: 10.0
    velocity: [0.5, 0, 0]
    angular_velocity: [0, 0, 90.0]
)",
                                         "spin.yaml");
  Solver<3> s(spec);
  const HistoryLayout<3> layout(s, {}, false);
  const auto& cols = layout.columns();
  ASSERT_GE(cols.size(), 26u);
  EXPECT_EQ(cols[7].name, "hourglass");
  EXPECT_EQ(cols[8].name, "eroded");  // issue 12: the eroded shells' energy, after hourglass
  EXPECT_EQ(cols[12].name, "element_work");  // issue 12: the work of the elements' forces, after damping_work
  EXPECT_EQ(cols[14].name, "box.x");
  EXPECT_EQ(cols[14].unit, "m");
  EXPECT_EQ(cols[22].name, "box.rz");
  EXPECT_EQ(cols[22].unit, "deg");
  advance(s, 0.5);
  const auto row = layout.row(s, 1e-3, {});
  ASSERT_EQ(row.size(), cols.size());
  // About the principal z axis the spin is steady: 90 deg/s for 0.5 s is 45 deg about z.
  EXPECT_NEAR(column(layout, row, "box.rz"), 45.0, 1e-6);
  EXPECT_NEAR(column(layout, row, "box.rx"), 0.0, 1e-9);
  EXPECT_NEAR(column(layout, row, "box.wz"), 90.0, 1e-9);
  EXPECT_NEAR(column(layout, row, "box.x"), 1.0 + 0.5 * 0.5, 1e-9);
  EXPECT_NEAR(column(layout, row, "box.vx"), 0.5, 1e-12);
  EXPECT_NEAR(column(layout, row, "t"), 0.5, 1e-12);
}

TEST(HistoryLayout, TwoDimensionalCoupledLayoutHasPhaseAndNSub) {
  const CaseSpec spec = load_case_string(R"(case: fall
dimension: 2
time: {end: 1.0, output_interval: 0.1, max_step: 1.0e-3}
gravity: [0, -9.81]
parts:
  - name: lid
    type: rigid
    shape: {polygon: {points: [[0, 0], [1, 0], [1, 1], [0, 1]], node_spacing: 0.25}}
    mass: 2.0
    angular_velocity: 30.0
)",
                                         "fall.yaml");
  Solver<2> s(spec);
  const HistoryLayout<2> layout(s, {}, true);
  EXPECT_EQ(layout.columns()[1].name, "phase");
  EXPECT_EQ(layout.columns()[4].unit, "J/m");  // kinetic, per metre in 2D
  EXPECT_EQ(layout.columns().back().name, "n_sub");
  advance(s, 0.2);
  const auto row = layout.row(s, 1e-3, {}, 1.0, 7.0);
  EXPECT_EQ(column(layout, row, "phase"), 1.0);
  EXPECT_EQ(column(layout, row, "n_sub"), 7.0);
  EXPECT_NEAR(column(layout, row, "lid.angle"), 30.0 * 0.2, 1e-9);
  EXPECT_NEAR(column(layout, row, "lid.omega"), 30.0, 1e-9);
  EXPECT_NEAR(column(layout, row, "lid.y"), 0.5 - 0.5 * 9.81 * 0.2 * 0.2, 1e-3 * 0.2);  // O(dt) half-step offset
}
