#include "wavestrike/fe/io/field_frames.hpp"

namespace wavestrike::fe {

namespace {

/// Points of the frame (the given nodes, in order) and their displacement and velocity fields.
template <int D>
std::pair<common::Field, common::Field> node_fields(const Model<D>& m, const std::vector<int>& ids,
                                                     common::FieldFrame& f) {
  common::Field disp{"displacement", 3, {}}, vel{"velocity", 3, {}};
  for (int n : ids) {
    for (int k = 0; k < D; ++k) f.points.push_back(m.x[n][k]);
    for (int k = 0; k < 3; ++k) {
      disp.values.push_back(k < D ? m.x[n][k] - m.x0[n][k] : 0.0);
      vel.values.push_back(k < D ? m.v[n][k] : 0.0);
    }
  }
  return {disp, vel};
}

/// The nodes a frame's cells use, numbered compactly in first-use order (frame point k is model node ids[k]).
struct CompactNodes {
  explicit CompactNodes(std::size_t model_nodes) : map(model_nodes, -1) {}
  long use(int n) {
    if (map[n] < 0) {
      map[n] = static_cast<long>(ids.size());
      ids.push_back(n);
    }
    return map[n];
  }
  std::vector<long> map;
  std::vector<int> ids;
};

}  // namespace

template <int D>
common::FieldFrame line_frame(const Solver<D>& s) {
  const auto& m = s.model();
  common::FieldFrame f;
  f.dim = D;
  f.time = s.time();
  f.topology = "Polyline";
  f.nodes_per_cell = 2;
  // points: all deformable-element nodes, numbered compactly
  CompactNodes nodes(m.nodes());
  for (const auto& e : m.trusses.nodes)
    for (int k : e) f.connectivity.push_back(nodes.use(k));
  for (const auto& e : m.beams.nodes)
    for (int k : e) f.connectivity.push_back(nodes.use(k));
  auto [disp, vel] = node_fields(m, nodes.ids, f);
  common::Field axial{"axial_force", 1, {}}, stress{"stress", 1, {}}, eps{"effective_plastic_strain", 1, {}};
  for (std::size_t e = 0; e < m.trusses.size(); ++e) {
    axial.values.push_back(m.trusses.axial_force[e]);
    stress.values.push_back(0.0);
    eps.values.push_back(0.0);
  }
  for (std::size_t e = 0; e < m.beams.size(); ++e) {
    axial.values.push_back(m.beams.axial_force[e]);
    stress.values.push_back(m.beams.max_stress[e]);
    eps.values.push_back(m.beams.max_eps_bar[e]);
  }
  f.point_fields = {disp, vel};
  f.cell_fields = {axial, stress, eps};
  return f;
}

template <int D>
common::FieldFrame shell_frame(const Solver<D>& s) {
  const auto& m = s.model();
  common::FieldFrame f;
  f.dim = D;
  f.time = s.time();
  f.topology = "Quadrilateral";
  f.nodes_per_cell = 4;
  CompactNodes nodes(m.nodes());
  for (const auto& e : m.shells.nodes)
    for (int k : e) f.connectivity.push_back(nodes.use(k));
  auto [disp, vel] = node_fields(m, nodes.ids, f);
  common::Field vm{"von_mises_stress", 1, m.shells.max_von_mises},
      eps{"effective_plastic_strain", 1, m.shells.max_eps_bar};
  f.point_fields = {disp, vel};
  f.cell_fields = {vm, eps};
  return f;
}

template <int D>
common::FieldFrame rigid_frame(const Solver<D>& s) {
  const auto& m = s.model();
  common::FieldFrame f;
  f.dim = D;
  f.time = s.time();
  f.topology = "Polyvertex";
  std::vector<int> ids;
  for (const auto& b : m.bodies) ids.insert(ids.end(), b.nodes.begin(), b.nodes.end());
  auto [disp, vel] = node_fields(m, ids, f);
  f.point_fields = {disp, vel};
  return f;
}

#define WAVESTRIKE_FE_FRAMES(D)                                  \
  template common::FieldFrame line_frame<D>(const Solver<D>&);  \
  template common::FieldFrame shell_frame<D>(const Solver<D>&); \
  template common::FieldFrame rigid_frame<D>(const Solver<D>&);
WAVESTRIKE_FE_FRAMES(2)
WAVESTRIKE_FE_FRAMES(3)
#undef WAVESTRIKE_FE_FRAMES

}  // namespace wavestrike::fe
