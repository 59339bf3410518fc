// wavestrike-conformance-sph: the fluid side of the back-end conformance suite. It stands where
// wavestrike-sph stands in a coupled job and applies a known, held force to every interface node, so the
// structure's response can be compared with a closed form; it records what the back end sends.
//
//   conformance_sph:
//     dt: 1.0e-4              # the window it proposes, s
//     force: [3.0, -2.0]      # on every node, N (2D: N/m), held over each window
//     force_from_window: 0    # the force acts from this window on (0 before)
//
// Writes (rank 0) DIR/setup.json (dim, node ids, tributary areas, initial positions: the handshake) and
// DIR/states.csv (window, phase, t_ticks, then x, v of every node at the window's start, %.17g), and
// DIR/restart.h5 at the restart windows (ticks and phase: what the launcher's --resume lines up).
#include <CLI/CLI.hpp>

#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "wavestrike/common/case_file.hpp"
#include "wavestrike/common/restart_file.hpp"
#include "wavestrike/common/run_output.hpp"
#include "wavestrike/coupling/participant.hpp"

int main(int argc, char** argv) {
  using namespace wavestrike;
  CLI::App app{"wavestrike-conformance-sph: held-force fluid stand-in for the back-end conformance suite"};
  std::string case_file, out_dir, restart;
  app.add_option("case", case_file)->required();
  app.add_option("--out", out_dir)->required();
  app.add_option("--restart", restart);
  CLI11_PARSE(app, argc, argv);

  coupling::Participant p(coupling::Role::sph, case_file, argc, argv);
  double dt = 0;
  long long from_window = 0;
  std::vector<double> force;
  try {
    const auto root = common::CaseNode::load_file(case_file);
    const auto s = root.map("conformance_sph");
    s.allow_keys({"dt", "force", "force_from_window"});
    dt = s.real("dt", common::Bounds::positive());
    force = s.real_list("force", 2);
    from_window = s.integer_or("force_from_window", 0, common::Bounds::non_negative());
    if (p.rank() == 0) common::make_output_dir(out_dir);
  } catch (const std::exception& e) {
    p.abort(e.what());
  }
  p.initialize();
  const auto& setup = p.setup();
  const int dim = setup.dim;
  if (force.size() != static_cast<std::size_t>(dim))
    p.abort("conformance_sph.force has " + std::to_string(force.size()) + " components, the structure is " +
            std::to_string(dim) + "D");
  const std::size_t n = p.node_count();
  if (p.rank() == 0) {
    const nlohmann::json j{{"dim", dim},
                           {"node_ids", setup.node_ids},
                           {"node_areas", setup.node_areas},
                           {"initial_positions", setup.initial_positions}};
    common::write_text_atomic(out_dir + "/setup.json", j.dump() + "\n");
  }
  std::string rows;
  std::vector<double> f(n * dim, 0.0);
  while (auto st = p.receive_interface()) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%lld,%d,%lld", static_cast<long long>(st->window), static_cast<int>(st->phase),
                  static_cast<long long>(st->t_ticks));
    rows += buf;
    for (const auto* a : {&st->positions, &st->velocities})
      for (double v : *a) {
        std::snprintf(buf, sizeof buf, ",%.17g", v);
        rows += buf;
      }
    rows += '\n';
    for (std::size_t i = 0; i < n; ++i)
      for (int d = 0; d < dim; ++d) f[i * dim + d] = st->window >= from_window ? force[d] / p.size() : 0.0;
    const coupling::Window w = p.send_forces(f, dt);
    if (p.rank() == 0 && (w.write_restart || w.ends_run)) {
      common::RestartData r;
      r.integers["ticks"] = {w.t_ticks + w.dt_ticks};
      r.texts["phase"] = w.phase == coupling::Phase::transient ? "transient" : "relaxed";
      r.write(out_dir + "/restart.h5");
    }
  }
  if (p.rank() == 0) {
    common::write_text_atomic(out_dir + "/states.csv", rows);
    common::write_text_atomic(out_dir + "/summary.json", nlohmann::json{{"program", "wavestrike-conformance-sph"},
                                                                        {"status", "ok"}}.dump() + "\n");
  }
  p.finalize();
  return 0;
}
