#include "wavestrike/coupler/run_summary.hpp"

#include <fstream>

namespace wavestrike::coupler {

namespace {
nlohmann::json read_or_null(const std::string& path) {
  std::ifstream in(path);
  if (!in) return nullptr;
  try {
    return nlohmann::json::parse(in);
  } catch (const std::exception&) {
    return nullptr;
  }
}

nlohmann::json at_or_null(const nlohmann::json& j, const char* key) {
  return j.is_object() && j.contains(key) ? j.at(key) : nlohmann::json(nullptr);
}
}  // namespace

nlohmann::json combine_summaries(const CouplingCase& c, const LaunchPlan& plan, int exit_code, double wall_s) {
  const nlohmann::json coupler = read_or_null(plan.coupler_out + "/summary.json");
  const nlohmann::json sph = read_or_null(plan.sph_out + "/summary.json");
  const nlohmann::json fe = read_or_null(plan.fe_out + "/summary.json");
  bool all_completed = exit_code == 0;
  // "ok" is every wavestrike program's status of a run that finished (sph, fe, coupler).
  for (const auto* s : {&coupler, &sph, &fe}) all_completed = all_completed && at_or_null(*s, "status") == "ok";

  nlohmann::json j;
  j["case"] = c.name;
  j["case_file"] = c.file;
  j["status"] = all_completed ? "ok" : "failed";
  j["exit_code"] = exit_code;
  j["backend"] = c.backend;
  j["sph_ranks"] = plan.sph_ranks;
  j["sph_threads"] = plan.sph_threads;
  // The count the SPH kept after timing its first windows (sph/summary.json), where it chose.
  j["sph_threads_used"] = at_or_null(sph, "threads");
  j["command"] = plan.command_line();
  j["wall_time_s"] = wall_s;
  j["t_end"] = at_or_null(coupler, "t_end");
  j["windows"] = at_or_null(coupler, "windows");
  j["windows_relaxation"] = at_or_null(coupler, "windows_relaxation");
  const nlohmann::json n_sub = at_or_null(coupler, "n_sub");
  j["mean_n_sub"] = at_or_null(n_sub, "mean");
  j["max_n_sub"] = at_or_null(n_sub, "max");
  const nlohmann::json wall = at_or_null(coupler, "wall");
  j["wall"] = {{"sph_compute_s", at_or_null(at_or_null(wall, "sph"), "compute_s")},
               {"sph_wait_s", at_or_null(at_or_null(wall, "sph"), "wait_s")},
               {"fe_compute_s", at_or_null(at_or_null(wall, "fe"), "compute_s")},
               {"fe_wait_s", at_or_null(at_or_null(wall, "fe"), "wait_s")},
               {"coupler_wait_s", nullptr},
               {"coupler_work_per_window_us", at_or_null(at_or_null(wall, "coupler"), "work_per_window_us")}};
  const nlohmann::json cw = at_or_null(wall, "coupler");
  if (cw.is_object() && cw.contains("wait_for_sph_s") && cw.contains("wait_for_fe_s"))
    j["wall"]["coupler_wait_s"] = cw["wait_for_sph_s"].get<double>() + cw["wait_for_fe_s"].get<double>();
  j["coupling_overhead_fraction"] = at_or_null(coupler, "coupling_overhead_fraction");
  j["wall"]["critical_compute_s"] = at_or_null(wall, "critical_compute_s");
  j["wall"]["coupler_loop_s"] = at_or_null(at_or_null(wall, "coupler"), "loop_s");
  j["energy"] = at_or_null(coupler, "energy");
  j["metrics"] = {{"sph", at_or_null(sph, "metrics")}, {"fe", at_or_null(fe, "metrics")}};
  j["participants"] = {{"coupler", at_or_null(coupler, "status")}, {"sph", at_or_null(sph, "status")}, {"fe", at_or_null(fe, "status")}};
  return j;
}

}  // namespace wavestrike::coupler
