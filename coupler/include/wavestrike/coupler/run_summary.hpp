#pragma once
// DIR/summary.json of a coupled run, written by the launcher beside DIR/coupler, DIR/sph and DIR/fe:
// what the coupler measured (windows, n_sub, wall time computing and waiting per side, energies) and
// the case metrics each participant wrote in its own summary.json.

#include <nlohmann/json.hpp>
#include <string>

#include "wavestrike/coupler/coupling_case.hpp"
#include "wavestrike/coupler/launch_plan.hpp"

namespace wavestrike::coupler {

/// Reads the three summaries under plan's folders (a missing or unreadable one is null) and combines
/// them. status: "ok" when exit_code is 0 and every summary says "ok", else "failed".
nlohmann::json combine_summaries(const CouplingCase& c, const LaunchPlan& plan, int exit_code, double wall_s);

}  // namespace wavestrike::coupler
