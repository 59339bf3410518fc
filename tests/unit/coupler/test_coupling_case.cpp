#include <gtest/gtest.h>

#include "wavestrike/common/sim_clock.hpp"
#include "wavestrike/coupler/coupling_case.hpp"

using namespace wavestrike::coupler;
using wavestrike::common::CaseError;
using wavestrike::common::CaseNode;
using wavestrike::common::SimClock;

namespace {
CouplingCase parse(const std::string& yaml) { return CouplingCase::from_node(CaseNode::load_string(yaml, "case.yaml")); }

std::string error_of(const std::string& yaml) {
  try {
    parse(yaml);
  } catch (const CaseError& e) {
    return e.what();
  }
  return "(no error)";
}

const char* kFull = R"(
time: {end: 0.5, output_interval: 0.01, cfl: 0.2}
sph: {particles: {dp: 0.01}, anything: [1, 2]}
fe: {mesh: plate.msh}
structure: {backend: fe, mesh: whatever}
coupling:
  n_sub: 12
  max_n_sub: 50
  relaxation: {duration: 0.25, constraints: no_rotation}
  window_timeout_s: 5
  output_interval: 0.02
)";
}  // namespace

TEST(CouplingCase, ReadsItsSectionAndIgnoresTheParticipants) {
  const CouplingCase c = parse(kFull);
  EXPECT_TRUE(c.coupled());
  EXPECT_EQ(c.backend, "fe");
  EXPECT_EQ(c.end_ticks, SimClock::to_ticks_nearest(0.5));
  EXPECT_EQ(c.output_interval_ticks, SimClock::to_ticks_nearest(0.02));
  EXPECT_TRUE(c.n_sub.fixed);
  EXPECT_EQ(c.n_sub.n_sub, 12);
  EXPECT_EQ(c.n_sub.max_n_sub, 50);
  EXPECT_EQ(c.relaxation_ticks, SimClock::to_ticks_nearest(0.25));
  EXPECT_EQ(c.relaxation_constraints, "no_rotation");
  EXPECT_EQ(c.window_timeout_s, 5.0);
}

TEST(CouplingCase, Defaults) {
  const CouplingCase c = parse("time: {end: 2.0}\nstructure: {backend: fake}\n");
  EXPECT_FALSE(c.n_sub.fixed);
  EXPECT_EQ(c.n_sub.max_n_sub, 1000);
  EXPECT_EQ(c.relaxation_ticks, 0);
  EXPECT_EQ(c.window_timeout_s, 60.0);
  EXPECT_EQ(c.output_interval_ticks, SimClock::to_ticks_nearest(0.02));  // t_end / 100
  EXPECT_EQ(parse("time: {end: 2.0, output_interval: 0.5}\nstructure: {backend: fake}\n").output_interval_ticks,
            SimClock::to_ticks_nearest(0.5));
  EXPECT_FALSE(parse("time: {end: 1.0}\nsph: {}\n").coupled());
}

TEST(CouplingCase, NSubAutoOrInteger) {
  EXPECT_FALSE(parse("time: {end: 1}\nstructure: {backend: fe}\ncoupling: {n_sub: auto}\n").n_sub.fixed);
  EXPECT_NE(error_of("time: {end: 1}\nstructure: {backend: fe}\ncoupling: {n_sub: often}\n")
                .find("case.yaml:3: key 'coupling.n_sub': expected `auto` or an integer >= 1, got 'often'"),
            std::string::npos)
      << error_of("time: {end: 1}\nstructure: {backend: fe}\ncoupling: {n_sub: often}\n");
  EXPECT_NE(error_of("time: {end: 1}\nstructure: {backend: fe}\ncoupling: {n_sub: 0}\n").find("coupling.n_sub"),
            std::string::npos);
  EXPECT_NE(error_of("time: {end: 1}\nstructure: {backend: fe}\ncoupling: {n_sub: 20, max_n_sub: 10}\n")
                .find("exceeds max_n_sub"),
            std::string::npos);
}

TEST(CouplingCase, UnknownKeysAreRejectedWithLineAndAllowedKeys) {
  const std::string e = error_of("time: {end: 1}\nstructure: {backend: fe}\ncoupling:\n  n_sub: auto\n  nsub_max: 3\n");
  EXPECT_NE(e.find("case.yaml:5: key 'coupling.nsub_max': unknown key (allowed: n_sub, max_n_sub, relaxation"),
            std::string::npos)
      << e;
  const std::string r =
      error_of("time: {end: 1}\nstructure: {backend: fe}\ncoupling: {relaxation: {duration: 1, damping: 2}}\n");
  EXPECT_NE(r.find("coupling.relaxation.damping"), std::string::npos) << r;
}

TEST(CouplingCase, BadValuesAreRejected) {
  EXPECT_NE(error_of("time: {end: -1}\nstructure: {backend: fe}\n").find("time.end"), std::string::npos);
  EXPECT_NE(error_of("structure: {backend: fe}\n").find("key 'time': missing required key"), std::string::npos);
  EXPECT_NE(error_of("time: {end: 1}\nstructure: {backend: abaqus}\n").find("unknown structure back end 'abaqus'"),
            std::string::npos);
  EXPECT_NE(error_of("time: {end: 1}\nstructure: {backend: fe}\ncoupling: {window_timeout_s: 0}\n")
                .find("coupling.window_timeout_s"),
            std::string::npos);
  EXPECT_NE(error_of("time: {end: 1}\nstructure: {backend: fe}\ncoupling: {relaxation: {duration: 1, "
                     "constraints: sideways}}\n")
                .find("'sideways' is not one of the allowed values (allowed: none, no_rotation)"),
            std::string::npos);
  EXPECT_NE(error_of("time: {end: 1.0e-13}\nstructure: {backend: fe}\n").find("shorter than the clock tick"),
            std::string::npos);
  EXPECT_NE(error_of("time: {end: 1}\ncoupling: {n_sub: 3}\n").find("needs a `structure:` section"),
            std::string::npos);
}
