#include "wavestrike/coupler/coupling_case.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>

#include "wavestrike/common/sim_clock.hpp"
#include "wavestrike/coupler/backends.hpp"

namespace wavestrike::coupler {

using common::Bounds;
using common::CaseNode;
using common::SimClock;

namespace {
std::int64_t to_ticks(const CaseNode& node, const std::string& key, double seconds) {
  const std::int64_t t = SimClock::to_ticks_nearest(seconds);
  if (t < 1) node.fail(key, fmt::format("{} s is shorter than the clock tick of {:g} s", seconds, SimClock::kTick));
  // Times in the case must be whole ticks (within rounding of the decimal input), so that windows
  // end exactly on them.
  if (std::abs(SimClock::seconds(t) - seconds) > 1e-9 * seconds + 0.5 * SimClock::kTick)
    node.fail(key, fmt::format("{} s is not a whole number of clock ticks ({:g} s)", seconds, SimClock::kTick));
  return t;
}

std::string case_name(const std::string& file) {
  const std::filesystem::path p(file);
  if (p.filename() == "case.yaml" && p.has_parent_path()) {
    const auto parent = std::filesystem::absolute(p).parent_path().filename().string();
    if (!parent.empty()) return parent;
  }
  return p.stem().string();
}
}  // namespace

CouplingCase CouplingCase::load(const std::string& file) { return from_node(CaseNode::load_file(file)); }

CouplingCase CouplingCase::from_node(const CaseNode& root) {
  CouplingCase c;
  c.file = root.file();
  c.name = root.has("name") ? root.text("name") : case_name(root.file());

  // time: owned jointly with the participants; the coupler reads only `end` (and `output_interval`
  // as the default of coupling.output_interval), so no allow_keys here.
  const CaseNode time = root.map("time");
  const double t_end = time.real("end", Bounds::positive());
  c.end_ticks = to_ticks(time, "end", t_end);

  if (auto structure = root.optional_map("structure")) {
    c.backend = structure->text("backend");
    if (!find_backend(c.backend))
      structure->fail("backend",
                      fmt::format("unknown structure back end '{}' (allowed: {})", c.backend, backend_names()));
  }

  const auto coupling = root.optional_map("coupling");
  if (coupling && !c.coupled())
    coupling->fail_here("a `coupling:` section needs a `structure:` section (a fluid-only case has no coupler)");
  const double default_output = time.has("output_interval") ? time.real("output_interval", Bounds::positive())
                                                            : t_end / 100.0;
  const double default_restart = time.has("restart_interval") ? time.real("restart_interval", Bounds::positive())
                                                             : t_end / 4.0;
  c.restart_interval_ticks = std::max<std::int64_t>(1, SimClock::to_ticks_nearest(default_restart));
  if (!coupling) {
    c.output_interval_ticks = std::max<std::int64_t>(1, SimClock::to_ticks_nearest(default_output));
    return c;
  }
  const CaseNode& s = *coupling;
  s.allow_keys({"n_sub", "max_n_sub", "relaxation", "window_timeout_s", "output_interval", "restart_interval"});
  if (s.has("restart_interval"))
    c.restart_interval_ticks = to_ticks(s, "restart_interval", s.real("restart_interval", Bounds::positive()));

  c.n_sub.max_n_sub = static_cast<int>(s.integer_or("max_n_sub", 1000, Bounds::closed(1, 1e9)));
  if (s.has("n_sub")) {
    if (s.text("n_sub") == "auto") {
      c.n_sub.fixed = false;
    } else {
      if (!s.child("n_sub").yaml().IsScalar()) s.fail("n_sub", "expected `auto` or an integer >= 1");
      try {
        c.n_sub.n_sub = static_cast<int>(s.integer("n_sub", Bounds::closed(1, 1e9)));
      } catch (const common::CaseError&) {
        s.fail("n_sub", fmt::format("expected `auto` or an integer >= 1, got '{}'", s.text("n_sub")));
      }
      c.n_sub.fixed = true;
      if (c.n_sub.n_sub > c.n_sub.max_n_sub)
        s.fail("n_sub", fmt::format("n_sub = {} exceeds max_n_sub = {}", c.n_sub.n_sub, c.n_sub.max_n_sub));
    }
  }
  c.window_timeout_s = s.real_or("window_timeout_s", 60.0, Bounds::closed(0.1, 86400.0));
  const double out = s.real_or("output_interval", default_output, Bounds::positive());
  c.output_interval_ticks = to_ticks(s.has("output_interval") ? s : time,
                                     s.has("output_interval") ? "output_interval" : "end", out);
  if (auto relax = s.optional_map("relaxation")) {
    relax->allow_keys({"duration", "constraints"});
    c.relaxation_ticks = to_ticks(*relax, "duration", relax->real("duration", Bounds::positive()));
    c.relaxation_constraints = relax->choice_or("constraints", "none", {"none", "no_rotation"});
  }
  return c;
}

}  // namespace wavestrike::coupler
